#ifndef vdrrRegistrationCase_h
#define vdrrRegistrationCase_h

// Registration cases with a known answer, made by the toolkit itself: a generated tree, clinical
// C-arm views, the toolkit's own angiograms of it (default realism: anatomy, noise, the guiding
// catheter) and a random pose offset to start from. `vdrr-bench registration` runs them; the tests
// use the same cases with the realism turned down.

#include "vdrrAngiogramOptions.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrScene.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace vdrr
{

struct RegistrationCaseOptions
{
  unsigned views = 2;         ///< 1 or 2
  double maxOffsetMm = 15;    ///< the start's translation: uniform in length up to this, any direction
  double maxRotationDeg = 10; ///< and its rotation about the tree's centre: uniform in angle, any axis
  AngiogramSettings imaging;  ///< defaults: the toolkit's default realism (labels are turned off)
  DetectorSpec detector { { { 512, 512 } }, Eigen::Vector2d(0.308, 0.308) };
  std::uint64_t seed = 1; ///< the cases' stream: case k draws from seed and k alone
};

struct RegistrationCase
{
  std::string name;       ///< preset, tree seed and views
  Scene truth;            ///< the tree where the frames see it
  Scene start;            ///< the tree moved by the offset: what registration starts from
  Eigen::Matrix4d answer; ///< x ↦ answer·x takes `start` back onto `truth`
  ProjectionGeometry views;
  std::vector<cv::Mat> frames; ///< 8-bit, one per view
};

/** Case `index`: LCA trees for even indices, RCA for odd ones (seed 1 + index / 2); the first view's
 * primary angle in −45…60°, secondary in −35…35°, a second view 60–110° of primary angle away from
 * it (as clinical pairs are), SID 950–1200 mm, SOD 700–800 mm. Deterministic in (seed, index). */
RegistrationCase MakeRegistrationCase(unsigned index, const RegistrationCaseOptions & options);

} // namespace vdrr

#endif
