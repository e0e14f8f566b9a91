<?xml version="1.0"?>
<!DOCTYPE RTKGEOMETRY>
<RTKThreeDCircularGeometry version="3">
    <SourceToIsocenterDistance>1000</SourceToIsocenterDistance>
    <SourceToDetectorDistance>1536</SourceToDetectorDistance>
    <ProjectionOffsetX>-2.5</ProjectionOffsetX>
  <Projection>
    <GantryAngle>0</GantryAngle>
    <Matrix>
                    -1536                   0                 2.5               -2500
                        0               -1536                   0                   0
                        0                   0                   1               -1000
    </Matrix>
  </Projection>
  <Projection>
    <GantryAngle>90</GantryAngle>
    <Matrix>
         2.49999999999991                   0                1536               -2500
                        0               -1536                   0                   0
                        1                   0 6.12323399573677e-17               -1000
    </Matrix>
  </Projection>
</RTKThreeDCircularGeometry>
