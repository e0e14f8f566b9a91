#ifndef vdrrEigen_h
#define vdrrEigen_h

// The one way VesselDRR includes Eigen (Debian's Eigen 3.4).
//
// Why this header exists: Debian's ITK 5.2 is built with its own internal Eigen 3.3.9 (under
// itkeigen/, ITK_USE_SYSTEM_EIGEN=OFF) whose headers share Eigen's include guards. When a
// translation unit includes both our Eigen 3.4 and an ITK header that pulls in its internal
// Eigenvalues module (itkSymmetricEigenAnalysis.h, reached from the image IO headers), the 3.3.9
// sources are compiled on top of the 3.4 core, which no longer defines EIGEN_USING_STD_MATH.
// Defining that one macro as 3.3.9 did is all those sources need.
#include <Eigen/Core>
#include <Eigen/Geometry>

#ifndef EIGEN_USING_STD_MATH
#define EIGEN_USING_STD_MATH(FUNC) using std::FUNC;
#endif

#endif
