# IO/Xml: XML documents as element trees, parsed with expat (the XML parser ITK uses), for the readers
# of RTK geometries and VTK XML polydata.
vdrr_add_module(NAME VesselDRRXml
  SOURCES src/vdrrXmlDocument.cxx
  PUBLIC_DEPENDS VesselDRRCommon
  PRIVATE_DEPENDS EXPAT::EXPAT)
