<?xml version="1.0"?>
<!DOCTYPE RTKGEOMETRY>
<RTKThreeDCircularGeometry version="3.0">
  <SourceToIsocenterDistance>1000</SourceToIsocenterDistance>
  <SourceToDetectorDistance>1536</SourceToDetectorDistance>
  <Scanner>bench C-arm</Scanner>
  <Projection>
    <GantryAngle>0</GantryAngle><Gantry>5</Gantry>
    <Matrix>
      -1536 0 0 0
      0 -1536 0 0
      0 0 1 -1000
    </Matrix>
  </Projection>
</RTKThreeDCircularGeometry>
