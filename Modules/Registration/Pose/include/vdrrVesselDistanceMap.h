#ifndef vdrrVesselDistanceMap_h
#define vdrrVesselDistanceMap_h

// What a registration compares a tree with: not the frame's grey levels (anatomy, noise, the
// display's window and the contrast's filling all change them) but where its vessels run. A frame
// becomes the distance from every pixel to the nearest vessel centreline seen in it, at one level of
// a detector-resolution pyramid; projected tree centrelines are then scored by the distances they
// land on (CentrelineDistanceMetric).

#include <opencv2/core.hpp>

#include <array>
#include <vector>

namespace vdrr
{

/** How a frame's vessels are found: Frangi vesselness weighted by a black top-hat at the level's
 * resolution, the strongest pixels kept, thinned to centrelines. Frangi's measure alone also answers
 * at the edge of anything dark (a collimator blade, the heart's border, a rib), where the Hessian
 * looks like half a tube; the top-hat (the closing minus the frame) is zero at a step edge and
 * positive in a valley, so their product keeps the vessels. */
struct VesselDistanceMapOptions
{
  /** Vesselness scales, in full-resolution pixels (divided by the level's factor, at least 1): a
   * coronary lumen of 1.5 to 5 mm is 7 to 25 pixels wide on a 512² frame of 0.3 mm pixels at the
   * heart's magnification. */
  std::vector<double> scales { 2.0, 3.0, 4.5, 6.5 };
  /** Frangi's structure weight c, in grey levels of the frame scaled to [0, 1]. Fixed, not Frangi's
   * default of half the frame's largest Hessian norm: the contrast-filled catheter is far darker
   * than any vessel and would set c so high that faint vessels fade. */
  double structureWeight = 0.03;
  /** The top-hat's disc, full-resolution pixels across: wider than the widest vessel. */
  double topHatPixels = 45;
  /** A band along the frame's border, as a fraction of its shorter side, where nothing counts as
   * vessel: the collimator's blades and the vignetting darken the border, and the filters' mirrored
   * border turns that dark band into a perfect tube. */
  double borderFraction = 0.05;
  /** Measure distances to the vessels' sub-pixel ridge (Steger's Newton step across the vessel at
   * each centreline pixel, from the Gaussian derivatives at the scale where its vesselness peaked),
   * across the vessel only, instead of to the nearest centreline pixel. Thinning puts a centreline
   * anywhere within half a pixel of the ridge, and a pixel's worth of bias is what a single view's
   * depth hides in. */
  bool subPixel = true;
  /** The fraction of the frame's pixels kept as vessel: the strongest responses. An angiogram's
   * filled vessels cover a few percent of it. */
  double vesselFraction = 0.07;
  /** Connected vessel pieces smaller than this fraction of the frame's pixels are dropped (noise and
   * anatomy's short dark edges). */
  double minimumPieceFraction = 0.0002;
};

/** \class VesselDistanceMap
 * \brief One frame's vessel centrelines at one pyramid level, as a distance map in pixels.
 *
 * Coordinates are the full-resolution frame's continuous pixel indices (pixel centres at integers,
 * as ProjectionView::ProjectionMatrix gives them); the map converts them to its level. The map
 * covers the frame less its border band (VesselDistanceMapOptions::borderFraction), where no vessel
 * is searched: a point that lands outside it is unseen, not far from a vessel (Covers()), so a tree
 * that runs off the frame, as trees do, is not pulled into it.
 */
class VesselDistanceMap
{
public:
  /** `frame`: one channel, 8 or 16 bits, dark vessels on a bright background; `factor`: the level's
   * downsampling (1, 2, 4, ...). Throws std::invalid_argument for an empty frame or a factor that
   * leaves fewer than 16 pixels a side. */
  VesselDistanceMap(const cv::Mat & frame, unsigned factor, const VesselDistanceMapOptions & options = {});

  /** Whether (u, v) (full-resolution indices) lies where vessels were searched. */
  bool Covers(double u, double v) const
  {
    return u >= m_Covered[0] && u <= m_Covered[2] && v >= m_Covered[1] && v <= m_Covered[3];
  }

  /** Distance in full-resolution pixels from (u, v) (full-resolution indices) to the nearest vessel
   * centreline, continued beyond the map's edge by the way back to it. With `du` and `dv`, also its
   * derivatives along u and v. Without subPixel: the centreline pixels' distance map, bilinear.
   * With it: from the nearest centreline pixel's ridge point, the distance across its vessel, plus
   * (in quadrature) how far beyond one pixel along it, so that a point past a vessel's end is still
   * drawn to it. */
  double Sample(double u, double v, double * du = nullptr, double * dv = nullptr) const;

  unsigned Factor() const { return m_Factor; }
  /** The level's vessel centrelines (CV_8U, 255 on them). */
  const cv::Mat & Centrelines() const { return m_Centrelines; }
  /** Whether the frame showed any vessel at all. */
  bool Empty() const { return m_Empty; }

  /** A sub-pixel ridge point (level pixels) and the unit normal across its vessel. */
  struct Ridge
  {
    double x = 0;
    double y = 0;
    double nx = 1;
    double ny = 0;
  };

private:
  unsigned m_Factor = 1;
  cv::Mat m_Centrelines;
  cv::Mat m_Distance; ///< CV_32F, level pixels
  bool m_Empty = true;
  std::vector<Ridge> m_Ridge;                         ///< by label − 1 (subPixel)
  cv::Mat m_Labels;                                   ///< CV_32S: label of the nearest centreline pixel (subPixel)
  std::array<double, 4> m_Covered { { 0, 0, 0, 0 } }; ///< u and v from, u and v to (full resolution)
};

} // namespace vdrr

#endif
