#ifndef vdrrRtkGeometryXml_h
#define vdrrRtkGeometryXml_h

#include "vdrrProjectionGeometry.h"

#include <string>

namespace vdrr
{

/** Read RTK's geometry XML (`RTKThreeDCircularGeometry`, version 3, as written by
 * rtk::ThreeDCircularProjectionGeometryXMLFileWriter) with ITK's XML support. RTK's file does
 * not describe the detector's pixel grid, so it is given: RTK places the projection-stack origin
 * so that the detector centre is at u = v = 0, and so does this reader.
 * Throws vdrr::InputError naming the file, the element and the value. */
ProjectionGeometry
ReadRtkGeometryFile(const std::string & file, const DetectorSpec & detector);

/** Write RTK's geometry XML atomically. Every view must be expressible in RTK's parameters
 * (ProjectionView::ToRtk); otherwise throws std::invalid_argument naming the view. */
void
WriteRtkGeometryFile(const ProjectionGeometry & geometry, const std::string & file);

} // namespace vdrr

#endif
