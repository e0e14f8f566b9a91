#ifndef vdrrPoseRegistration_h
#define vdrrPoseRegistration_h

// Finding a vessel tree's pose in the C-arm frame from one or more angiogram frames
// (vdrr-register, vesseldrr.register): the rigid (or similarity) transform that lays the tree's
// projected centrelines onto the frames' vessels. Built on ITK's v4 registration framework: an
// Euler3DTransform (or Similarity3DTransform) about the tree's centre, the CentrelineDistanceMetric,
// an ExhaustiveOptimizerv4 over the translation (one view: across its ray, the turn about it and tilts
// across it) for capture range, then a
// RegularStepGradientDescentOptimizerv4 at each level of a detector-resolution pyramid, the
// metric's robust width narrowing from level to level, and an AmoebaOptimizerv4 polish. Last, the
// tree rendered by the exact projector against the frames (VesselImageMetric), from the winner and
// from distant runners-up: a search of the first view's depth and PowellOptimizerv4 in coordinates
// along that view's axes.

#include "vdrrGeneralizedCylinder.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrValueRange.h"
#include "vdrrVesselDistanceMap.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <array>
#include <string>
#include <vector>

namespace vdrr
{

/** One level of the pyramid. */
struct PoseRegistrationLevel
{
  unsigned factor = 1;          ///< detector downsampling
  double robustWidthPixels = 4; ///< the metric's c, in full-resolution pixels
  double stepMm = 0.5;          ///< the optimiser's first step, mm of point motion
  unsigned iterations = 100;    ///< at most
};

struct PoseRegistrationOptions
{
  /** Also find an isotropic scale (Similarity3DTransform), for a tree whose size is not known (a
   * generated tree, an atlas). */
  bool scale = false;
  /** Coarse to fine. The defaults suit 512² to 1024² frames of a heart-sized tree. (A level at 1/4
   * with c = 40 pixels, once the first, was dropped: at so wide a kernel nearly any pose lies near
   * some vessel or edge, and descents started at the true pose left it by 8 to 27 mm in 8 of 50
   * one-view benchmark cases, where 1/2 and full resolution keep them within 0.4 mm.) */
  std::vector<PoseRegistrationLevel> levels { { 2, 12, 1.0, 150 }, { 1, 3, 0.3, 150 } };
  /** The translation searched exhaustively (±searchMm along each world axis, steps of
   * searchStepMm) at the coarsest level before the first descent; 0 turns the search off. With one
   * view (from a point source, without `scale`): the translation across its ray and the turn about
   * it up to ±searchDeg, in steps of searchStepMm of point motion, at each of 5 × 5 tilts about the
   * axes across the ray up to ±searchTiltDeg (0: untilted only); its depth is not searched. */
  double searchMm = 24;
  double searchStepMm = 2;
  double searchDeg = 12;
  double searchTiltDeg = 8;
  /** The search's best local minima (one view: of all its tilts) each descend through every level;
   * the lowest final value wins. */
  unsigned searchStarts = 8;
  /** The final derivative-free polish (AmoebaOptimizerv4, with restarts) at the finest level, of the
   * `polishStarts` best descents; 0 iterations: none. */
  unsigned polishIterations = 1500;
  unsigned polishStarts = 2;
  /** Then the tree itself, rendered by the exact projector, against the frames' vessels
   * (VesselImageMetric): from the winning descent (and the next `imageStarts` − 1 best whose
   * centreline value is within 20% of the best and which lie more than imageSeparationMm, mean
   * point distance, from each one before them), each of N views at 1/(N·imageFactor) of its
   * detector's resolution, a search of the first view's depth and at most imageIterations sweeps of
   * Powell's method; the lowest image value whose centreline value stays within 20% wins. 0
   * iterations: none. Not with `scale`, nor with parallel-beam views (the stage moves the views by
   * their source). */
  unsigned imageIterations = 20;
  unsigned imageStarts = 3;
  double imageSeparationMm = 3;
  unsigned imageFactor = 1;
  /** Spacing of the centreline points, mm of arc length. */
  double pointStepMm = 1.0;
  VesselDistanceMapOptions vessels;
  /** The pose to start from, applied to the tree first (identity: the tree as given). */
  Eigen::Matrix4d initial = Eigen::Matrix4d::Identity();

  /** Throws vdrr::InputError (no file; the field named as in the report, `search_mm`,
   * `levels[1].factor`, `initial`) unless every option is in its range and `initial` is a
   * similarity. RegisterPose calls it; vdrr-register checks its options against the same ranges. */
  void Validate() const;
  static ValueRange SearchRangeMm();
  static ValueRange SearchRangeDeg();
  static ValueRange PointStepMm();
};

/** What one level of the registration did. */
struct PoseRegistrationLevelReport
{
  PoseRegistrationLevel level;
  std::vector<double> values; ///< the metric's value at each iteration
  std::string stop;           ///< the optimiser's stop condition
};

struct PoseRegistrationResult
{
  /** x ↦ matrix·x takes the tree as given to where the frames see it (the initial pose included). */
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  /** The ITK transform's parameters and their names (Euler3DTransform: angles about x, y, z in
   * radians, then the translation in mm; Similarity3DTransform: versor, translation, scale), about
   * `centre`, the tree's centreline centroid after the initial pose. They move the tree after the
   * initial pose. */
  std::string transform;
  std::vector<double> parameters;
  std::vector<std::string> parameterNames;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double initialValue = 0; ///< the metric at the start, at the finest level's width
  double finalValue = 0;   ///< and at the end
  Eigen::Vector3d searchTranslation =
    Eigen::Vector3d::Zero(); ///< how far the exhaustive search's best moved the centre
  /** The winning start's levels. */
  std::vector<PoseRegistrationLevelReport> levels;
  /** Per start, in the order of their values after the descent (before the polish): its value in
   * the search (NaN for the pose as given) and its final value. */
  std::vector<std::array<double, 2>> startValues;
  /** Per view, the vessel centrelines found in its frame at the last (finest) level (CV_8U, 255 on
   * them), what the metric measured distances to (vdrr-register --vessel-maps writes them). */
  std::vector<cv::Mat> vesselCentrelines;
  /** The image stage (0 without it): VesselImageMetric's value (1 − the views' mean correlation)
   * where it started and where it ended, its renders and its time; the views' downsampling in it
   * (PoseRegistrationOptions::imageFactor × views), and the model's blur σ (in those pixels) and
   * display response k (VesselImageMetric::SetBlur, SetResponse) that looked most like the frames. */
  double imageInitialValue = 0;
  double imageFinalValue = 0;
  std::size_t imageRenders = 0;
  double imageSeconds = 0;
  unsigned imageFactor = 0;
  double imageBlur = 0;
  double imageResponse = 0;
  double seconds = 0;     ///< the whole registration, vessel maps included
  double mapSeconds = 0;  ///< of which the frames' vessel maps
  std::size_t points = 0; ///< centreline points used
};

/** The tree's centreline points every `step` mm (both ends included) and each one's weight, the arc
 * length it stands for. Order: cylinder by cylinder, along each. */
void SampleCentrelinePoints(const CompiledScene & tree,
                            double step,
                            std::vector<Eigen::Vector3d> & points,
                            std::vector<double> & weights);

/** Register `tree` to `frames` (one per view of `views`, in order; one channel, 8 or 16 bits, each
 * the size of its view's detector; `frameNames` name them in messages, `treeName` the tree). Throws
 * vdrr::InputError with one line naming the frame or the tree: a count or size that does not match
 * the views, a tree none of whose points any view sees (at the initial pose), a frame with no
 * vessel found in it, a frame too small for the pyramid, a tree without centrelines; and options
 * out of range (PoseRegistrationOptions::Validate). */
PoseRegistrationResult RegisterPose(const CompiledScene & tree,
                                    const ProjectionGeometry & views,
                                    const std::vector<cv::Mat> & frames,
                                    const std::vector<std::string> & frameNames,
                                    const PoseRegistrationOptions & options = {},
                                    const std::string & treeName = "tree");

/** The mean distance between the points moved by `estimated` and by `truth` (the mean target
 * registration error when the points are the tree's centreline). */
double MeanPointDistance(const std::vector<Eigen::Vector3d> & points,
                         const Eigen::Matrix4d & estimated,
                         const Eigen::Matrix4d & truth);

/** The same, counting only each error's component across `view`'s ray through the true point (what
 * the view sees of it: in-plane, at the point's depth). */
double MeanInPlaneDistance(const std::vector<Eigen::Vector3d> & points,
                           const Eigen::Matrix4d & estimated,
                           const Eigen::Matrix4d & truth,
                           const ProjectionView & view);

/** `vesseldrr-pose/1`: the matrix, the transform's parameters and names, the centre. */
nlohmann::ordered_json PoseToJson(const PoseRegistrationResult & result);
/** `vesseldrr-registration-report/1`: options, metric values per iteration per level, times. */
nlohmann::ordered_json RegistrationReportToJson(const PoseRegistrationResult & result,
                                                const PoseRegistrationOptions & options);
/** The matrix of a pose file (PoseToJson's), checked to be a similarity; InputError naming the
 * file and field otherwise. */
Eigen::Matrix4d ReadPoseMatrix(const std::string & file);

} // namespace vdrr

#endif
