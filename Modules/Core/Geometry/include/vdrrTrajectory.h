#ifndef vdrrTrajectory_h
#define vdrrTrajectory_h

#include "vdrrEigen.h"
#include <cstddef>
#include <memory>
#include <vector>

namespace vdrr
{

/** \class Trajectory
 * \brief A space curve t(u), u in [0, 1]: the centreline of a generalised cylinder (Documentation/Method.md §1).
 *
 * A new kind of trajectory is added by deriving from this class; nothing downstream of
 * the sections (the projectors) needs to know about it.
 */
class Trajectory
{
public:
  virtual ~Trajectory() = default;

  /** Position t(u). */
  virtual Eigen::Vector3d Evaluate(double u) const = 0;

  /** Derivative t'(u). */
  virtual Eigen::Vector3d Derivative(double u) const = 0;

  /** Parameter values where the curve's pieces join (0 and 1 included); slicing brackets
   * crossings between consecutive breakpoints so that no piece is stepped over. */
  virtual std::vector<double> Breakpoints() const { return { 0.0, 1.0 }; }

  /** An upper bound of |t'(u)| over piece k, [Breakpoints()[k], Breakpoints()[k + 1]], or infinity
   * (the default) when none is known. With it the arc-length table strides where the curve cannot
   * reach the next section's end yet, instead of stepping through every piece in 4096 steps. */
  virtual double SpeedBound(std::size_t piece) const;
};

/** \class HermiteTrajectory
 * \brief Cubic Hermite curve from end points and end tangents: t'(0) = T0, t'(1) = T1 (Documentation/Method.md §1). */
class HermiteTrajectory : public Trajectory
{
public:
  HermiteTrajectory(const Eigen::Vector3d & p0,
                    const Eigen::Vector3d & p1,
                    const Eigen::Vector3d & t0,
                    const Eigen::Vector3d & t1);

  Eigen::Vector3d Evaluate(double u) const override;
  Eigen::Vector3d Derivative(double u) const override;
  /** Three times the longest leg of the curve's Bézier control polygon (the derivative of a cubic
   * Bézier curve is a quadratic one on those legs, inside their convex hull). */
  double SpeedBound(std::size_t piece) const override;

  const Eigen::Vector3d & P0() const { return m_P0; }
  const Eigen::Vector3d & P1() const { return m_P1; }
  const Eigen::Vector3d & T0() const { return m_T0; }
  const Eigen::Vector3d & T1() const { return m_T1; }

private:
  Eigen::Vector3d m_P0, m_P1, m_T0, m_T1;
};

/** \class CentrelineTrajectory
 * \brief A chain of cubic Hermite spans through measured centreline points, with centripetal
 * Catmull-Rom tangents (Documentation/Method.md §1 [beyond]).
 *
 * The global parameter u is the centripetal knot parameter scaled to [0, 1]: point k sits at
 * u_k = Breakpoints()[k] = (sum_{j<k} |p_{j+1} - p_j|^(1/2)) / (sum over all spans), and each span
 * runs over [u_k, u_{k+1}]. The Catmull-Rom tangents are derivatives with respect to that knot
 * parameter, so the curve is C1 in u at the joints (equal parameter intervals per span would make
 * it only G1: the derivative would jump in length wherever consecutive chords differ).
 * Consecutive duplicate points are rejected by the constructor.
 */
class CentrelineTrajectory : public Trajectory
{
public:
  explicit CentrelineTrajectory(std::vector<Eigen::Vector3d> points);

  Eigen::Vector3d Evaluate(double u) const override;
  Eigen::Vector3d Derivative(double u) const override;
  std::vector<double> Breakpoints() const override;
  /** The span's own bound, divided by its length in u. */
  double SpeedBound(std::size_t piece) const override;

  const std::vector<Eigen::Vector3d> & Points() const { return m_Points; }

private:
  /** Span index and the local parameter in [0,1] for a global u. */
  std::pair<std::size_t, double> Locate(double u) const;

  std::vector<Eigen::Vector3d> m_Points;
  std::vector<double> m_Knots; ///< u_k of each point: 0, increasing, 1
  std::vector<HermiteTrajectory> m_Spans;
};

} // namespace vdrr

#endif
