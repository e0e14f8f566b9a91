#include "vdrrArcLengthTable.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace vdrr
{

namespace
{
/** Parameter steps used to bracket the first chord crossing. A step must be small enough that the
 * curve cannot leave and re-enter the sphere of radius d within it; 1/4096 of the average piece of
 * a cubic chain is far below any bend a vessel can have at d >= 0.01 mm, and the cost is paid once
 * per cylinder. (A centreline's pieces are not equally long in u, but u follows the square root of
 * their chords, so a short piece also gets a short spatial step.) */
constexpr int StepsPerPiece = 4096;
constexpr int BisectionIterations = 60;
/** A section whose end tangents turn 45° or more from its chord is shortened (halved, at most
 * eight times: d/256); a smooth vessel at d = 0.5 mm turns a few degrees per section. The interior
 * test of a section needs both ends within 90° of the chord. */
constexpr double CosineOfSharpestTurn = 0.70710678118654752;
constexpr double MaximumShortening = 256;
} // namespace

ArcLengthTable::ArcLengthTable(const Trajectory & trajectory, double chordLength)
  : m_ChordLength(chordLength)
  , m_ShortestChord(chordLength)
{
  if (!(chordLength > 0) || !std::isfinite(chordLength))
  {
    throw std::invalid_argument("section length must be a positive number");
  }
  const std::vector<double> breaks = trajectory.Breakpoints();
  const double step = 1.0 / (StepsPerPiece * static_cast<double>(breaks.size() - 1));

  m_U.push_back(0.0);
  m_Z.push_back(0.0);
  double ui = 0.0;
  Eigen::Vector3d pi = trajectory.Evaluate(ui);
  std::size_t pieceOfUi = 0;

  // Documentation/Method.md §2: march from u_i until the chord first reaches c, then bisect on the
  // bracket. Where the trajectory bounds its speed M on the current piece, a point at distance r
  // from p_i cannot reach distance c within (c − r)/M, so the march strides that far at once: it
  // still finds the first crossing, in far fewer evaluations (a tenth of the instructions for the
  // coronary scene's tables). Returns the crossing, or nothing when the curve ends first.
  const auto crossing = [&](double c) -> std::optional<double>
  {
    const double c2 = c * c;
    std::size_t piece = pieceOfUi;
    double lo = ui;
    double r = 0;
    double hi = ui;
    bool crossed = false;
    while (hi < 1.0)
    {
      while (piece + 2 < breaks.size() && lo >= breaks[piece + 1])
      {
        ++piece;
      }
      double advance = step;
      const double speed = trajectory.SpeedBound(piece);
      if (speed > 0 && std::isfinite(speed))
      {
        advance = std::max(step, std::min((c - r) / speed, breaks[piece + 1] - lo));
      }
      hi = std::min(1.0, lo + advance);
      const double distance2 = (trajectory.Evaluate(hi) - pi).squaredNorm();
      if (distance2 >= c2)
      {
        crossed = true;
        break;
      }
      lo = hi;
      r = std::sqrt(distance2);
    }
    if (!crossed)
    {
      return std::nullopt;
    }
    for (int it = 0; it < BisectionIterations; ++it)
    {
      const double mid = 0.5 * (lo + hi);
      if ((trajectory.Evaluate(mid) - pi).squaredNorm() >= c2)
      {
        hi = mid;
      }
      else
      {
        lo = mid;
      }
    }
    return hi;
  };
  // Whether the tangents at both ends of the chord from u_i to u turn less than the limit from it.
  const auto gentle = [&](double u)
  {
    const Eigen::Vector3d chord = (trajectory.Evaluate(u) - pi).normalized();
    const Eigen::Vector3d t0 = trajectory.Derivative(ui).normalized();
    const Eigen::Vector3d t1 = trajectory.Derivative(u).normalized();
    return t0.dot(chord) > CosineOfSharpestTurn && t1.dot(chord) > CosineOfSharpestTurn;
  };

  for (;;)
  {
    double c = chordLength;
    std::optional<double> next = crossing(c);
    // Near a tight bend (real centrelines have kinks) the section is shortened until its ends
    // turn less than the limit from its chord, instead of refusing the curve.
    while (next && !gentle(*next) && c > chordLength / MaximumShortening)
    {
      c *= 0.5;
      next = crossing(c);
    }
    if (!next)
    {
      break;
    }
    if (c < chordLength)
    {
      ++m_ShortenedSections;
      m_ShortestChord = std::min(m_ShortestChord, c);
    }
    ui = *next;
    pi = trajectory.Evaluate(ui);
    while (pieceOfUi + 2 < breaks.size() && ui >= breaks[pieceOfUi + 1])
    {
      ++pieceOfUi;
    }
    m_U.push_back(ui);
    m_Z.push_back(m_Z.back() + c);
    if (ui >= 1.0)
    {
      return;
    }
  }
  // The last section is shorter and ends at u = 1. A remainder far below d would make a
  // degenerate section: merge it into the previous one by moving that entry to u = 1.
  const Eigen::Vector3d end = trajectory.Evaluate(1.0);
  const double rest = (end - pi).norm();
  if (rest < 1e-6 * chordLength && m_U.size() > 1)
  {
    m_U.back() = 1.0;
    return;
  }
  if (rest <= 0)
  {
    throw std::invalid_argument("trajectory has zero length");
  }
  m_U.push_back(1.0);
  m_Z.push_back(m_Z.back() + rest);
}

double
ArcLengthTable::ParameterAtDistance(double z) const
{
  if (z <= 0)
  {
    return 0;
  }
  if (z >= m_Z.back())
  {
    return 1;
  }
  const auto it = std::upper_bound(m_Z.begin(), m_Z.end(), z);
  const std::size_t k = static_cast<std::size_t>(it - m_Z.begin()) - 1;
  const double f = (z - m_Z[k]) / (m_Z[k + 1] - m_Z[k]);
  return m_U[k] + f * (m_U[k + 1] - m_U[k]);
}

double
ArcLengthTable::DistanceAtParameter(double u) const
{
  if (u <= 0)
  {
    return 0;
  }
  if (u >= 1)
  {
    return m_Z.back();
  }
  const auto it = std::upper_bound(m_U.begin(), m_U.end(), u);
  const std::size_t k = static_cast<std::size_t>(it - m_U.begin()) - 1;
  const double f = (u - m_U[k]) / (m_U[k + 1] - m_U[k]);
  return m_Z[k] + f * (m_Z[k + 1] - m_Z[k]);
}

} // namespace vdrr
