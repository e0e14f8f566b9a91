#include "vdrrTreeGenerator.h"

#include "vdrrGeneralizedCylinder.h"
#include "vdrrPortableRandom.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace vdrr
{

namespace
{

constexpr double Pi = 3.14159265358979323846;
constexpr double StepLength = 1.0;      // mm between centreline points
constexpr double ClearanceMargin = 0.5; // mm added to the sum of radii while growing
constexpr double RepulsionRange = 4.0;  // mm beyond the sum of radii where neighbours push
constexpr double MaximumTaper = 0.04;   // relative radius loss per mm
constexpr double CellSize = 6.0;        // mm, spatial hash of the samples grown so far

/** The ellipsoid the centrelines walk on (the epicardium inflated by the surface offset). */
class Surface
{
public:
  Surface(const HeartModel & heart, double offset)
    : m_Centre(heart.centre)
    , m_Axes(heart.Axes())
    , m_Semi(heart.semiAxes + Eigen::Vector3d::Constant(offset))
  {
  }

  const Eigen::Vector3d & Centre() const { return m_Centre; }
  Eigen::Vector3d Axis(int i) const { return m_Axes.col(i); }

  /** Radial projection in the ellipsoid's scaled coordinates: cheap, smooth and exact on the surface. */
  Eigen::Vector3d Project(const Eigen::Vector3d & p) const
  {
    const Eigen::Vector3d local = m_Axes.transpose() * (p - m_Centre);
    return m_Centre + (p - m_Centre) / local.cwiseQuotient(m_Semi).norm();
  }

  Eigen::Vector3d Normal(const Eigen::Vector3d & p) const
  {
    const Eigen::Vector3d local = m_Axes.transpose() * (p - m_Centre);
    return (m_Axes * local.cwiseQuotient(m_Semi.cwiseProduct(m_Semi))).normalized();
  }

  /** The surface point in ellipsoidal angles: theta 0 at the base, π at the apex; phi from the
   * anterior axis toward the lateral one. */
  Eigen::Vector3d At(double theta, double phi) const
  {
    const Eigen::Vector3d local(-m_Semi[0] * std::cos(theta),
                                m_Semi[1] * std::sin(theta) * std::cos(phi),
                                m_Semi[2] * std::sin(theta) * std::sin(phi));
    return m_Centre + m_Axes * local;
  }

  /** Where the ray from an inside point c along d leaves the ellipsoid. */
  Eigen::Vector3d RayHit(const Eigen::Vector3d & c, const Eigen::Vector3d & d) const
  {
    const Eigen::Vector3d lc = (m_Axes.transpose() * (c - m_Centre)).cwiseQuotient(m_Semi);
    const Eigen::Vector3d ld = (m_Axes.transpose() * d).cwiseQuotient(m_Semi);
    const double a = ld.squaredNorm();
    const double b = 2 * lc.dot(ld);
    const double cc = lc.squaredNorm() - 1;
    const double t = (-b + std::sqrt(std::max(0.0, b * b - 4 * a * cc))) / (2 * a);
    return c + t * d;
  }

  /** The vector v with its normal component (at p) removed, normalised. */
  Eigen::Vector3d Tangential(const Eigen::Vector3d & p, const Eigen::Vector3d & v) const
  {
    const Eigen::Vector3d n = Normal(p);
    return (v - v.dot(n) * n).normalized();
  }

  /** Angles of the surface point p: (theta, phi) as in At(). */
  std::pair<double, double> AnglesOf(const Eigen::Vector3d & p) const
  {
    const Eigen::Vector3d s = (m_Axes.transpose() * (p - m_Centre)).cwiseQuotient(m_Semi);
    return { std::atan2(std::hypot(s.y(), s.z()), -s.x()), std::atan2(s.z(), s.y()) };
  }

private:
  Eigen::Vector3d m_Centre;
  Eigen::Matrix3d m_Axes;
  Eigen::Vector3d m_Semi;
};

/** Turn a tangent direction h about the surface normal n by angle a (positive toward n × h). */
Eigen::Vector3d
Turn(const Eigen::Vector3d & h, const Eigen::Vector3d & n, double a)
{
  return (std::cos(a) * h + std::sin(a) * n.cross(h)).normalized();
}

/** A plane curve on the surface (a groove): the points where rays from `centre` in the plane
 * (g1, g2) at angle psi leave the ellipsoid. Vessels follow it with psi increasing. */
struct Guide
{
  bool active = false;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d g1 = Eigen::Vector3d::UnitX();
  Eigen::Vector3d g2 = Eigen::Vector3d::UnitY();
  double psiEnd = 0;

  Eigen::Vector3d Point(const Surface & surface, double psi) const
  {
    return surface.RayHit(centre, std::cos(psi) * g1 + std::sin(psi) * g2);
  }
  /** Angle of p about the centre in the plane, unwrapped to be near `near`. */
  double Psi(const Eigen::Vector3d & p, double near) const
  {
    const Eigen::Vector3d d = p - centre;
    double psi = std::atan2(d.dot(g2), d.dot(g1));
    while (psi < near - Pi)
      psi += 2 * Pi;
    while (psi > near + Pi)
      psi -= 2 * Pi;
    return psi;
  }
  double ArcLength(const Surface & surface, double from, double to) const
  {
    if (from >= to)
      return 0;
    const int steps = 32;
    double length = 0;
    Eigen::Vector3d previous = Point(surface, from);
    for (int i = 1; i <= steps; ++i)
    {
      const Eigen::Vector3d next = Point(surface, from + (to - from) * i / steps);
      length += (next - previous).norm();
      previous = next;
    }
    return length;
  }
  double RemainingLength(const Surface & surface, double psi) const { return ArcLength(surface, psi, psiEnd); }
};

/** What kind of branch a candidate bifurcation starts; named kinds get anatomical plans. */
enum class BranchKind
{
  Generic,
  Diagonal,
  ObtuseMarginal,
  RightVentricular,
  AcuteMarginal,
  Posterior // PDA at the crux; the RCA continues as the PLB
};

struct Candidate
{
  double at = 0; ///< distance along the vessel, or the guide angle when atGuide
  bool atGuide = false;
  double k = 0.5; ///< side radius / parent end radius
  int side = 0;   ///< +1 / -1 around the normal; 0: from sideVector
  Eigen::Vector3d sideVector = Eigen::Vector3d::Zero();
  BranchKind kind = BranchKind::Generic;
  std::string name;             ///< the side vessel's name for named kinds (a prefix when numbered)
  bool numbered = false;        ///< D1, D2, ...: numbered in the order they are accepted
  std::string continuationName; ///< the vessel's name after this bifurcation, when it changes
  double targetRadius = 0;      ///< when positive, the parent's taper aims at this radius here
};

struct VesselPlan
{
  std::string name;
  double length = 50; ///< planned; a guide may end the vessel before
  double terminalRadius = 0.5;
  Guide guide;
  bool hasTarget = false;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double targetGain = 0.04; ///< mm^-1 per radian of heading error
  double guideGain = 0.2;
  double guideLookahead = 0.15; ///< radians of the guide's angle
  double tortuosityScale = 1.0;
  std::vector<Candidate> candidates;
};

struct Piece
{
  std::string vessel;
  int parent = -1;
  int startJunction = -1;
  int endJunction = -1;
  int generation = 0;
  int order = 0;
  bool side = false;
  double angleDeg = 0;
  std::vector<Eigen::Vector3d> points;
  std::vector<double> radii;
  int firstSample = 0;  ///< sample index of points[sampleOffset]
  int sampleOffset = 1; ///< the root's first point is a sample; a child's is its parent's last
};

struct Junction
{
  Eigen::Vector3d position;
  double neighbourhood; ///< JunctionNeighbourhood(r0) less a step, while growing
};

struct Sample
{
  Eigen::Vector3d position;
  double radius;
  int piece;
};

struct CellKey
{
  int x, y, z;
  bool operator==(const CellKey & o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash
{
  std::size_t operator()(const CellKey & k) const
  {
    return (static_cast<std::size_t>(k.x) * 73856093u) ^ (static_cast<std::size_t>(k.y) * 19349663u) ^
           (static_cast<std::size_t>(k.z) * 83492791u);
  }
};

CellKey
CellOf(const Eigen::Vector3d & p)
{
  return { static_cast<int>(std::floor(p.x() / CellSize)),
           static_cast<int>(std::floor(p.y() / CellSize)),
           static_cast<int>(std::floor(p.z() / CellSize)) };
}

double
MurrayAngle(double r0, double ra, double rb)
{
  // Murray's minimum-volume optimum (Zamir 1976): cos θa = (r0^4 + ra^4 − rb^4) / (2 r0^2 ra^2).
  const double c = (std::pow(r0, 4) + std::pow(ra, 4) - std::pow(rb, 4)) / (2 * r0 * r0 * ra * ra);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

class Grower
{
public:
  Grower(const TreeGeneratorOptions & options)
    : m_Options(options)
    , m_Surface(options.heart, options.surfaceOffset)
    , m_Random(options.seed)
  {
  }

  GeneratedTree Run();

private:
  struct Mark
  {
    std::size_t pieces, samples, junctions;
    std::map<std::string, int> subCounter;
    std::map<std::string, int> namedCounter;
    int vesselCounter;
  };

  Mark MarkNow() const
  {
    return { m_Pieces.size(), m_Samples.size(), m_Junctions.size(), m_SubCounter, m_NamedCounter, m_VesselCounter };
  }

  void Rollback(const Mark & mark)
  {
    // Samples are appended in order, so each is the last of its cell when it is removed.
    while (m_Samples.size() > mark.samples)
    {
      auto & cell = m_Grid[CellOf(m_Samples.back().position)];
      cell.pop_back();
      m_Samples.pop_back();
    }
    m_Pieces.resize(mark.pieces);
    m_Junctions.resize(mark.junctions);
    m_SubCounter = mark.subCounter;
    m_NamedCounter = mark.namedCounter;
    m_VesselCounter = mark.vesselCounter;
  }

  void AddSample(const Eigen::Vector3d & p, double radius, int piece)
  {
    m_Grid[CellOf(p)].push_back(static_cast<int>(m_Samples.size()));
    m_Samples.push_back({ p, radius, piece });
  }

  int NewPiece(const std::string & vessel,
               int parent,
               int startJunction,
               int generation,
               int order,
               bool side,
               double angleDeg,
               const Eigen::Vector3d & start,
               double radius)
  {
    Piece piece;
    piece.vessel = vessel;
    piece.parent = parent;
    piece.startJunction = startJunction;
    piece.generation = generation;
    piece.order = order;
    piece.side = side;
    piece.angleDeg = angleDeg;
    piece.points.push_back(start);
    piece.radii.push_back(radius);
    piece.firstSample = static_cast<int>(m_Samples.size());
    piece.sampleOffset = startJunction >= 0 ? 1 : 0;
    if (startJunction < 0)
    {
      AddSample(start, radius, static_cast<int>(m_Pieces.size()));
    }
    m_Pieces.push_back(std::move(piece));
    return static_cast<int>(m_Pieces.size()) - 1;
  }

  /** Set the radii of a piece's points: exponential from its start radius at rate `rate`, and its
   * samples' radii to the same values. */
  void SetPieceRadii(int index, double rate)
  {
    Piece & piece = m_Pieces[index];
    const double r = piece.radii.front();
    double s = 0;
    for (std::size_t k = 1; k < piece.points.size(); ++k)
    {
      s += (piece.points[k] - piece.points[k - 1]).norm();
      piece.radii[k] = r * std::exp(-rate * s);
    }
    UpdateSamples(index);
  }

  void UpdateSamples(int index)
  {
    const Piece & piece = m_Pieces[index];
    for (std::size_t k = piece.sampleOffset; k < piece.points.size(); ++k)
    {
      m_Samples[piece.firstSample + k - piece.sampleOffset].radius = piece.radii[k];
    }
  }

  bool Exempt(int pieceA, const Eigen::Vector3d & a, int pieceB, const Eigen::Vector3d & b) const
  {
    const Piece & A = m_Pieces[pieceA];
    const Piece & B = m_Pieces[pieceB];
    for (int ja : { A.startJunction, A.endJunction })
    {
      if (ja < 0 || (ja != B.startJunction && ja != B.endJunction))
        continue;
      const Junction & j = m_Junctions[ja];
      if ((a - j.position).norm() < j.neighbourhood && (b - j.position).norm() < j.neighbourhood)
        return true;
    }
    return false;
  }

  /** Whether p (of piece `piece`, radius at most r) would come too close to another segment; also
   * the push (a tangential vector) of the segments nearby. */
  /** Reserve a guided vessel's groove ahead of it; returns how many points were added. */
  std::size_t Reserve(const VesselPlan & plan, const Eigen::Vector3d & start, double radius, int vessel)
  {
    if (!plan.guide.active)
      return 0;
    const double first = plan.guide.Psi(start, 0);
    const double length = plan.guide.ArcLength(m_Surface, first, plan.guide.psiEnd);
    const int n = static_cast<int>(std::ceil(length / StepLength));
    for (int i = 1; i <= n; ++i)
    {
      const Eigen::Vector3d q = plan.guide.Point(m_Surface, first + (plan.guide.psiEnd - first) * i / n);
      m_ReservedGrid[CellOf(q)].push_back(static_cast<int>(m_Reserved.size()));
      m_Reserved.push_back({ q, radius + 1.0, vessel });
    }
    return static_cast<std::size_t>(std::max(n, 0));
  }

  void Unreserve(std::size_t count)
  {
    for (std::size_t i = 0; i < count; ++i)
    {
      m_ReservedGrid[CellOf(m_Reserved.back().position)].pop_back();
      m_Reserved.pop_back();
    }
  }

  /** Reserved points are exempt near a bifurcation of the piece (twice as far as segments sharing
   * it are: the vessel that will run there wanders off its groove by a few millimetres). */
  bool ExemptReserved(int piece, const Eigen::Vector3d & a, const Eigen::Vector3d & b) const
  {
    const Piece & A = m_Pieces[piece];
    for (int ja : { A.startJunction, A.endJunction })
    {
      if (ja < 0)
        continue;
      const Junction & j = m_Junctions[ja];
      if ((a - j.position).norm() < 2 * j.neighbourhood && (b - j.position).norm() < 2 * j.neighbourhood)
        return true;
    }
    return false;
  }

  bool Blocked(const Eigen::Vector3d & p, double r, int piece, int vessel, Eigen::Vector3d * push) const
  {
    const CellKey c = CellOf(p);
    bool blocked = false;
    if (push)
      push->setZero();
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
        {
          const auto it = m_Grid.find({ c.x + dx, c.y + dy, c.z + dz });
          if (it == m_Grid.end())
            continue;
          for (int i : it->second)
          {
            const Sample & s = m_Samples[i];
            if (s.piece == piece)
              continue;
            const Eigen::Vector3d d = p - s.position;
            const double distance = d.norm();
            const double gap = distance - r - s.radius;
            if (gap >= RepulsionRange)
              continue;
            if (Exempt(piece, p, s.piece, s.position))
              continue;
            if (gap < ClearanceMargin)
              blocked = true;
            if (push && distance > 0)
              *push += d / distance * (1 - std::max(0.0, gap) / RepulsionRange);
          }
          const auto rt = m_ReservedGrid.find({ c.x + dx, c.y + dy, c.z + dz });
          if (rt == m_ReservedGrid.end())
            continue;
          for (int i : rt->second)
          {
            const Sample & s = m_Reserved[i];
            if (s.piece == vessel)
              continue;
            const Eigen::Vector3d d = p - s.position;
            const double distance = d.norm();
            const double gap = distance - r - s.radius;
            if (gap >= RepulsionRange || ExemptReserved(piece, p, s.position))
              continue;
            if (gap < ClearanceMargin)
              blocked = true;
            if (push && distance > 0)
              *push += d / distance * (1 - std::max(0.0, gap) / RepulsionRange);
          }
        }
    return blocked;
  }

  /** The taper rate that brings radius r at (s, psi) to the next target radius (a candidate's, or
   * the terminal radius at the end), counting the Murray drops of the candidates before it. */
  /** Whether a continuation could walk its first millimetres past its new sibling: otherwise
   * the bifurcation would leave a stub. The probe piece is a scratch copy that is taken back. */
  bool ContinuationIsFree(const Eigen::Vector3d & start,
                          Eigen::Vector3d heading,
                          double radius,
                          int parentPiece,
                          int vessel)
  {
    const Mark mark = MarkNow();
    const int probe = NewPiece("", parentPiece, m_Pieces[parentPiece].endJunction, 0, 0, false, 0, start, radius);
    Eigen::Vector3d p = start;
    bool free = true;
    for (int i = 0; i < 8 && free; ++i)
    {
      const Eigen::Vector3d q = m_Surface.Project(p + StepLength * heading);
      free = i < 2 || !Blocked(q, radius, probe, vessel, nullptr);
      heading = m_Surface.Tangential(q, q - p);
      p = q;
    }
    Rollback(mark);
    return free;
  }

  double TaperRate(const VesselPlan & plan, std::size_t nextCandidate, double r, double s, double psi, double remaining)
    const
  {
    double factor = 1;
    double target = plan.terminalRadius;
    const double g = m_Options.murrayExponent;
    for (std::size_t i = nextCandidate; i < plan.candidates.size(); ++i)
    {
      const Candidate & c = plan.candidates[i];
      if (c.targetRadius > 0)
      {
        target = c.targetRadius;
        remaining = c.atGuide ? plan.guide.ArcLength(m_Surface, psi, c.at) : c.at - s;
        break;
      }
      factor *= std::pow(1 - std::pow(c.k, g), 1 / g);
    }
    remaining = std::max(remaining, 10.0);
    const double rate = std::log(r * factor / target) / remaining;
    return std::clamp(rate, 0.0, MaximumTaper);
  }

  std::vector<Candidate> GenericCandidates(double radius, double length)
  {
    std::vector<Candidate> candidates;
    const double spacing = std::max(12.0, 4 * radius + 8);
    double s = spacing + m_Random.Uniform(0, 8);
    while (s < length - 10)
    {
      Candidate c;
      c.at = s;
      c.k = m_Random.Uniform(0.45, 0.8);
      c.side = m_Random.Sign();
      candidates.push_back(c);
      s += std::max(spacing, m_Random.Uniform(12, 25));
    }
    return candidates;
  }

  /** A guide along the plane through the heart's centre that holds p and the heading: on the
   * ellipsoid, the smooth curve that leaves p in that direction; psiEnd where its arc is `length`. */
  Guide PlaneGuide(const Eigen::Vector3d & p, const Eigen::Vector3d & heading, double length) const
  {
    Guide guide;
    guide.active = true;
    guide.centre = m_Surface.Centre();
    guide.g1 = (p - guide.centre).normalized();
    guide.g2 = (heading - heading.dot(guide.g1) * guide.g1).normalized();
    double psi = length / (p - guide.centre).norm();
    for (int i = 0; i < 3; ++i)
    {
      psi *= length / guide.ArcLength(m_Surface, 0, psi);
    }
    guide.psiEnd = std::min(psi, 1.8 * Pi);
    return guide;
  }

  /** Small unnamed branches between a main vessel's named ones (the LAD's right-ventricular twigs,
   * the RCA's further RV branches), at least `gap` mm from any other bifurcation; candidates stay
   * in the order the vessel reaches them. */
  void AddSmallBranches(VesselPlan & plan, double psiStart, double gap, const Eigen::Vector3d & sideVector)
  {
    auto position = [&](const Candidate & c)
    { return c.atGuide ? plan.guide.ArcLength(m_Surface, psiStart, c.at) : c.at; };
    std::vector<std::pair<double, Candidate>> all;
    for (const Candidate & c : plan.candidates)
      all.emplace_back(position(c), c);
    const double end =
      plan.guide.active ? std::min(plan.length, plan.guide.RemainingLength(m_Surface, psiStart)) : plan.length;
    for (double at = m_Random.Uniform(12, 20); at < end - 15; at += m_Random.Uniform(12, 20))
    {
      Candidate c;
      c.at = at;
      c.k = m_Random.Uniform(0.3, 0.45);
      c.sideVector = sideVector;
      const bool clear =
        std::all_of(all.begin(), all.end(), [&](const auto & o) { return std::abs(o.first - at) >= gap; });
      if (clear)
        all.emplace_back(at, c);
    }
    std::stable_sort(all.begin(), all.end(), [](const auto & a, const auto & b) { return a.first < b.first; });
    plan.candidates.clear();
    for (const auto & [at, c] : all)
      plan.candidates.push_back(c);
  }

  VesselPlan GenericPlan(const std::string & name,
                         double radius,
                         const Eigen::Vector3d & at,
                         const Eigen::Vector3d & heading)
  {
    VesselPlan plan;
    plan.name = name;
    plan.length = std::clamp(50 * radius * m_Random.Uniform(0.8, 1.25), 12.0, 80.0);
    plan.terminalRadius = std::min(radius, m_Random.Uniform(0.42, 0.55));
    // Unnamed branches follow the smooth plane curve they leave on (no U-turns toward a target
    // behind them), and their paths can be kept free of the branches that grow before them.
    plan.guide = PlaneGuide(at, heading, plan.length + 5);
    plan.guideGain = m_Options.preset == TreePreset::Random && radius >= 0.8 ? 0.1 : 0.05;
    plan.candidates = GenericCandidates(radius, plan.length);
    return plan;
  }

  std::string SubName(const std::string & vessel)
  {
    if (m_Options.preset == TreePreset::Random)
    {
      std::ostringstream s;
      s << 'S';
      s.width(3);
      s.fill('0');
      s << ++m_VesselCounter;
      return s.str();
    }
    return vessel + "." + std::to_string(++m_SubCounter[vessel]);
  }

  VesselPlan SidePlan(const Candidate & c,
                      const std::string & parentVessel,
                      const Eigen::Vector3d & at,
                      double radius,
                      const Eigen::Vector3d & heading)
  {
    const double phi = m_Surface.AnglesOf(at).second;
    VesselPlan plan;
    plan.terminalRadius = std::min(radius, m_Random.Uniform(0.42, 0.55));
    plan.hasTarget = true;
    plan.targetGain = 0.04;
    switch (c.kind)
    {
      case BranchKind::Generic:
        return GenericPlan(SubName(parentVessel), radius, at, heading);
      case BranchKind::Diagonal:
        plan.target = m_Surface.At(m_Random.Uniform(2.2, 2.6), phi + m_Random.Uniform(0.5, 0.9));
        plan.length = m_Random.Uniform(40, 65) * std::min(1.0, radius / 0.9);
        break;
      case BranchKind::ObtuseMarginal:
        plan.target = m_Surface.At(m_Random.Uniform(2.3, 2.7), phi + m_Random.Uniform(0.0, 0.3));
        plan.length = m_Random.Uniform(40, 60) * std::min(1.0, radius / 0.9);
        break;
      case BranchKind::RightVentricular:
        plan.target = m_Surface.At(m_Random.Uniform(1.9, 2.3), phi + m_Random.Uniform(0.4, 0.7));
        plan.length = m_Random.Uniform(25, 40);
        break;
      case BranchKind::AcuteMarginal:
        plan.target = m_Surface.At(m_Random.Uniform(2.4, 2.7), phi + m_Random.Uniform(-0.1, 0.1));
        plan.length = m_Random.Uniform(40, 60);
        break;
      case BranchKind::Posterior:
      {
        // Down the posterior interventricular groove: the meridian through the crux.
        plan.hasTarget = false;
        plan.guide.active = true;
        plan.guide.centre = m_Surface.Centre();
        plan.guide.g1 = -m_Surface.Axis(0);
        plan.guide.g2 = std::cos(phi) * m_Surface.Axis(1) + std::sin(phi) * m_Surface.Axis(2);
        plan.guide.psiEnd = m_Random.Uniform(2.4, 2.8);
        plan.length = m_Random.Uniform(45, 75);
        break;
      }
    }
    plan.name = c.numbered ? c.name + std::to_string(m_NamedCounter[c.name] + 1) : c.name;
    plan.candidates = GenericCandidates(radius, plan.length);
    return plan;
  }

  /** Grow one vessel (and, depth first, its side branches) from a bifurcation or the ostium;
   * returns its length. */
  double GrowVessel(VesselPlan plan,
                    int startJunction,
                    int parentPiece,
                    const Eigen::Vector3d & start,
                    Eigen::Vector3d heading,
                    double startRadius,
                    int generation,
                    int order,
                    bool side,
                    double angleDeg,
                    int vessel = -1);

  TreeGeneratorOptions m_Options;
  Surface m_Surface;
  PortableRandom m_Random;
  std::vector<Piece> m_Pieces;
  std::vector<Junction> m_Junctions;
  std::vector<Sample> m_Samples;
  std::unordered_map<CellKey, std::vector<int>, CellHash> m_Grid;
  /** Where guided vessels are going to run (their grooves ahead), kept free of the side branches
   * that grow before them; `piece` holds the owning vessel's id. */
  std::vector<Sample> m_Reserved;
  std::unordered_map<CellKey, std::vector<int>, CellHash> m_ReservedGrid;
  int m_NextVessel = 0;
  std::map<std::string, int> m_SubCounter;
  std::map<std::string, int> m_NamedCounter; ///< accepted branches of each numbered kind (D, OM)
  int m_VesselCounter = 0;

public:
  void GrowLca();
  void GrowRca();
  void GrowRandom();
  GeneratedTree Assemble() const;
};

double
Grower::GrowVessel(VesselPlan plan,
                   int startJunction,
                   int parentPiece,
                   const Eigen::Vector3d & start,
                   Eigen::Vector3d heading,
                   double startRadius,
                   int generation,
                   int order,
                   bool side,
                   double angleDeg,
                   int vessel)
{
  // A vessel reserved by its caller keeps that reservation; others reserve their own groove.
  std::size_t reserved = 0;
  if (vessel < 0)
  {
    vessel = m_NextVessel++;
    reserved = Reserve(plan, start, startRadius, vessel);
  }
  const double g = m_Options.murrayExponent;
  // Tortuosity: curvature from two sinusoids of random wavelength and phase, smooth at any step.
  const double lambda1 = m_Random.Uniform(12, 25);
  const double lambda2 = m_Random.Uniform(5, 9);
  const double phase1 = m_Random.Uniform(0, 2 * Pi);
  const double phase2 = m_Random.Uniform(0, 2 * Pi);
  const double amplitude = m_Options.tortuosity * plan.tortuosityScale;

  int piece = NewPiece(plan.name, parentPiece, startJunction, generation, order, side, angleDeg, start, startRadius);
  double pieceStart = 0;
  double radius = startRadius;
  double s = 0;
  Eigen::Vector3d p = start;
  std::size_t next = 0;
  double psi = plan.guide.active ? plan.guide.Psi(p, 0) : 0;
  auto remaining = [&](double at, double angle)
  {
    return plan.guide.active ? std::min(plan.length - at, plan.guide.RemainingLength(m_Surface, angle))
                             : plan.length - at;
  };
  double rate = TaperRate(plan, 0, radius, 0, psi, remaining(0, psi));

  while (s < plan.length && (!plan.guide.active || psi < plan.guide.psiEnd))
  {
    const Eigen::Vector3d n = m_Surface.Normal(p);
    const Eigen::Vector3d lateral = n.cross(heading);
    double curvature =
      amplitude * (std::sin(2 * Pi * s / lambda1 + phase1) + 0.6 * std::sin(2 * Pi * s / lambda2 + phase2));
    Eigen::Vector3d desired = Eigen::Vector3d::Zero();
    double gain = 0;
    if (plan.guide.active)
    {
      desired = plan.guide.Point(m_Surface, psi + plan.guideLookahead) - p;
      gain = plan.guideGain;
    }
    else if (plan.hasTarget && (plan.target - p).norm() > 5)
    {
      desired = plan.target - p;
      gain = plan.targetGain;
    }
    if (gain > 0)
    {
      const double error = std::atan2(desired.dot(lateral), desired.dot(heading));
      curvature += gain * error;
    }
    Eigen::Vector3d push;
    Blocked(p, radius, piece, vessel, &push);
    curvature += 0.25 * push.dot(lateral);
    const double maximum = 1 / std::max(6.0, 3 * radius);
    curvature = std::clamp(curvature, -maximum, maximum);
    if (m_Pieces[piece].points.size() == 1)
    {
      curvature = 0; // leave the bifurcation at the branching angle
    }
    heading = Turn(heading, n, curvature * StepLength);

    const Eigen::Vector3d q = m_Surface.Project(p + StepLength * heading);
    // A continuation's first steps lie in its own bifurcation's neighbourhood: never stop there.
    const bool mayStop = m_Pieces[piece].points.size() >= 3 || m_Pieces[piece].side || startJunction < 0;
    if (Blocked(q, radius, piece, vessel, nullptr) && mayStop)
    {
      break;
    }
    heading = m_Surface.Tangential(q, q - p);
    s += (q - p).norm();
    p = q;
    m_Pieces[piece].points.push_back(p);
    m_Pieces[piece].radii.push_back(radius);
    AddSample(p, radius, piece);
    if (plan.guide.active)
    {
      psi = plan.guide.Psi(p, psi);
    }

    while (next < plan.candidates.size() &&
           (plan.candidates[next].atGuide ? psi >= plan.candidates[next].at : s >= plan.candidates[next].at))
    {
      const Candidate c = plan.candidates[next++];
      if (order + 1 > m_Options.maximumDepth || remaining(s, psi) < 10)
      {
        continue;
      }
      const double r0 = radius * std::exp(-rate * (s - pieceStart));
      const double r2 = c.k * r0;
      const double r1 = std::pow(std::pow(r0, g) - std::pow(r2, g), 1 / g);
      if (r2 < m_Options.minimumRadius || r1 < plan.terminalRadius)
      {
        continue;
      }
      const double theta1 = MurrayAngle(r0, r1, r2);
      const double theta2 = MurrayAngle(r0, r2, r1);
      const Eigen::Vector3d normal = m_Surface.Normal(p);
      int sign = c.side;
      if (sign == 0)
      {
        sign = normal.cross(heading).dot(c.sideVector) >= 0 ? 1 : -1;
      }
      const Eigen::Vector3d sideHeading = Turn(heading, normal, sign * theta2);
      const Eigen::Vector3d continuation = Turn(heading, normal, -sign * theta1);

      // Close the piece here (tentatively) and grow the side branch against everything so far.
      SetPieceRadii(piece, rate);
      m_Pieces[piece].radii.back() = r0;
      UpdateSamples(piece);
      const Mark mark = MarkNow();
      m_Junctions.push_back({ p, JunctionNeighbourhood(r0) - StepLength });
      const int junction = static_cast<int>(m_Junctions.size()) - 1;
      m_Pieces[piece].endJunction = junction;
      VesselPlan sidePlan = SidePlan(c, plan.name, p, r2, sideHeading);
      const double minimumLength = std::max(8.0, 0.35 * sidePlan.length);
      const double grown =
        GrowVessel(sidePlan, junction, piece, p, sideHeading, r2, generation + 1, order + 1, true, theta2 * 180 / Pi);
      if (grown < minimumLength || !ContinuationIsFree(p, continuation, r1, piece, vessel))
      {
        Rollback(mark);
        m_Pieces[piece].endJunction = -1;
        continue;
      }
      if (c.numbered)
      {
        ++m_NamedCounter[c.name];
      }
      if (!c.continuationName.empty())
      {
        plan.name = c.continuationName;
      }
      piece = NewPiece(plan.name, piece, junction, generation + 1, order, false, theta1 * 180 / Pi, p, r1);
      generation += 1;
      pieceStart = s;
      radius = r1;
      heading = continuation;
      rate = TaperRate(plan, next, radius, s, psi, remaining(s, psi));
    }
  }

  // The last piece ends at the terminal radius where the taper allows.
  const double length = s - pieceStart;
  double lastRate = 0;
  if (length > 0 && radius > plan.terminalRadius)
  {
    lastRate = std::min(MaximumTaper, std::log(radius / plan.terminalRadius) / length);
  }
  SetPieceRadii(piece, lastRate);
  Unreserve(reserved);
  return s;
}

void
Grower::GrowLca()
{
  const double g = m_Options.murrayExponent;
  const Eigen::Vector3d e1 = m_Surface.Axis(0);
  const Eigen::Vector3d e2 = m_Surface.Axis(1);
  const Eigen::Vector3d e3 = m_Surface.Axis(2);
  const double thetaJ = m_Random.Uniform(0.85, 1.0);
  const double phiA = m_Random.Uniform(0.30, 0.45);
  const Eigen::Vector3d meridian = std::cos(phiA) * e2 + std::sin(phiA) * e3;
  const Eigen::Vector3d towardLeft = -std::sin(phiA) * e2 + std::cos(phiA) * e3;

  VesselPlan lad;
  lad.name = "LAD";
  lad.length = m_Random.Uniform(115, 140);
  lad.terminalRadius = m_Random.Uniform(0.5, 0.62);
  lad.guide.active = true;
  lad.guide.g1 = -e1;
  lad.guide.g2 = meridian;
  lad.guide.psiEnd = Pi + m_Random.Uniform(0.0, 0.25); // round the apex a little
  const Eigen::Vector3d J = lad.guide.Point(m_Surface, thetaJ);
  const Eigen::Vector3d n = m_Surface.Normal(J);
  const Eigen::Vector3d a = m_Surface.Tangential(J, lad.guide.Point(m_Surface, thetaJ + 0.02) - J);

  VesselPlan lcx;
  lcx.name = "LCX";
  lcx.length = m_Random.Uniform(65, 90);
  lcx.terminalRadius = m_Random.Uniform(0.5, 0.6);
  lcx.guide.active = true;
  lcx.guide.centre = m_Surface.Centre() + (J - m_Surface.Centre()).dot(e1) * e1;
  lcx.guide.g1 = (J - lcx.guide.centre).normalized();
  lcx.guide.g2 = e1.cross(lcx.guide.g1);
  if (lcx.guide.g2.dot(towardLeft) < 0)
    lcx.guide.g2 = -lcx.guide.g2;
  lcx.guide.psiEnd = m_Random.Uniform(1.9, 2.5);
  const Eigen::Vector3d c = m_Surface.Tangential(J, lcx.guide.Point(m_Surface, 0.02) - J);

  // Diagonals leave the LAD toward the lateral wall, marginals the LCX toward the apex.
  double at = m_Random.Uniform(22, 32);
  const int diagonals = m_Random.Chance(0.6) ? 3 : 2;
  const std::array<std::pair<double, double>, 3> diagonalK { { { 0.6, 0.72 }, { 0.55, 0.68 }, { 0.5, 0.65 } } };
  for (int i = 0; i < diagonals; ++i)
  {
    Candidate d;
    d.at = at;
    d.k = m_Random.Uniform(diagonalK[i].first, diagonalK[i].second);
    d.sideVector = towardLeft;
    d.kind = BranchKind::Diagonal;
    d.name = "D";
    d.numbered = true;
    lad.candidates.push_back(d);
    at += m_Random.Uniform(22, 32);
  }
  AddSmallBranches(lad, thetaJ, 12, -towardLeft);
  at = m_Random.Uniform(19, 30);
  const int marginals = m_Random.Chance(0.5) ? 3 : 2;
  for (int i = 0; i < marginals; ++i)
  {
    Candidate m;
    m.at = at;
    m.k = m_Random.Uniform(0.5, 0.7);
    m.sideVector = e1;
    m.kind = BranchKind::ObtuseMarginal;
    m.name = "OM";
    m.numbered = true;
    lcx.candidates.push_back(m);
    at += m_Random.Uniform(18, 28);
  }

  // LM: its end radius splits into LAD and LCX by Murray's law; its direction is set so that
  // the LAD leaves it by θ1 down the groove and the LCX by θ2 on the other side.
  const double R = m_Random.Uniform(2.1, 2.4);
  const double lmLength = m_Random.Uniform(6, 13);
  const double r0 = R * m_Random.Uniform(0.96, 0.99);
  const double rLad = m_Random.Uniform(0.80, 0.87) * r0;
  const double rLcx = std::pow(std::pow(r0, g) - std::pow(rLad, g), 1 / g);
  const double theta1 = MurrayAngle(r0, rLad, rLcx);
  const double theta2 = MurrayAngle(r0, rLcx, rLad);
  const int sign = n.cross(a).dot(c) >= 0 ? 1 : -1;
  const Eigen::Vector3d incoming = Turn(a, n, sign * theta1);
  const Eigen::Vector3d lcxHeading = Turn(incoming, n, sign * theta2);

  // Walk the LM backward from the bifurcation to its ostium, then turn it round.
  std::vector<Eigen::Vector3d> back { J };
  Eigen::Vector3d h = -incoming;
  Eigen::Vector3d p = J;
  const double phase = m_Random.Uniform(0, 2 * Pi);
  double walked = 0;
  while (walked < lmLength - 1e-9)
  {
    const Eigen::Vector3d normal = m_Surface.Normal(p);
    const double curvature = 0.5 * m_Options.tortuosity * std::sin(2 * Pi * walked / 20 + phase);
    h = Turn(h, normal, curvature * StepLength);
    const double step = std::min(StepLength, lmLength - walked);
    const Eigen::Vector3d q = m_Surface.Project(p + step * h);
    h = m_Surface.Tangential(q, q - p);
    walked += (q - p).norm();
    p = q;
    back.push_back(p);
  }
  if (back.size() >= 3 && (back[back.size() - 1] - back[back.size() - 2]).norm() < 0.3)
  {
    back.erase(back.end() - 2); // no point closer than the slicing resolves
  }
  const int lm = NewPiece("LM", -1, -1, 0, 0, false, 0, back.back(), R);
  for (std::size_t k = back.size() - 1; k-- > 0;)
  {
    m_Pieces[lm].points.push_back(back[k]);
    m_Pieces[lm].radii.push_back(R);
    AddSample(back[k], R, lm);
  }
  double length = 0;
  for (std::size_t k = 1; k < m_Pieces[lm].points.size(); ++k)
    length += (m_Pieces[lm].points[k] - m_Pieces[lm].points[k - 1]).norm();
  SetPieceRadii(lm, std::log(R / r0) / length);
  m_Pieces[lm].radii.back() = r0;
  UpdateSamples(lm);
  m_Junctions.push_back({ J, JunctionNeighbourhood(r0) - StepLength });
  m_Pieces[lm].endJunction = 0;

  // The diagonals grow before the LCX: keep its groove free for it.
  const int lcxVessel = m_NextVessel++;
  const std::size_t lcxReserved = Reserve(lcx, J, rLcx, lcxVessel);
  GrowVessel(lad, 0, lm, J, a, rLad, 1, 0, false, theta1 * 180 / Pi);
  GrowVessel(lcx, 0, lm, J, lcxHeading, rLcx, 1, 1, true, theta2 * 180 / Pi, lcxVessel);
  Unreserve(lcxReserved);
}

void
Grower::GrowRca()
{
  const Eigen::Vector3d e1 = m_Surface.Axis(0);
  const Eigen::Vector3d e2 = m_Surface.Axis(1);
  const Eigen::Vector3d e3 = m_Surface.Axis(2);
  const double thetaR = m_Random.Uniform(1.0, 1.15);
  const double phiR = m_Random.Uniform(-0.35, -0.15);
  const double phiA = m_Random.Uniform(0.30, 0.45);
  const double phiP = phiA + Pi; // the posterior groove: the septum's other edge
  const Eigen::Vector3d start = m_Surface.At(thetaR, phiR);

  VesselPlan rca;
  rca.name = "RCA";
  rca.length = 250; // the groove ends it
  rca.terminalRadius = m_Random.Uniform(0.42, 0.55);
  rca.guide.active = true;
  rca.guide.centre = m_Surface.Centre() + (start - m_Surface.Centre()).dot(e1) * e1;
  rca.guide.g1 = (start - rca.guide.centre).normalized();
  rca.guide.g2 = e1.cross(rca.guide.g1);
  const Eigen::Vector3d towardRight = std::sin(phiR) * e2 - std::cos(phiR) * e3;
  if (rca.guide.g2.dot(towardRight) < 0)
    rca.guide.g2 = -rca.guide.g2;
  auto ringAngle = [&](double phi)
  {
    const Eigen::Vector3d d = std::cos(phi) * e2 + std::sin(phi) * e3;
    double psi = std::atan2(d.dot(rca.guide.g2), d.dot(rca.guide.g1));
    if (psi < 0)
      psi += 2 * Pi;
    return psi;
  };
  const double psiCrux = ringAngle(phiP);
  rca.guide.psiEnd = psiCrux + m_Random.Uniform(0.4, 0.8);
  const Eigen::Vector3d heading = m_Surface.Tangential(start, rca.guide.Point(m_Surface, 0.02) - start);

  double at = m_Random.Uniform(22, 32);
  const double psiAm = ringAngle(-Pi / 2 + m_Random.Uniform(-0.2, 0.2));
  Candidate rv;
  rv.at = at;
  rv.k = m_Random.Uniform(0.3, 0.45);
  rv.sideVector = e1;
  rv.kind = BranchKind::RightVentricular;
  rv.name = "RV";
  rca.candidates.push_back(rv);
  Candidate am;
  am.at = psiAm;
  am.atGuide = true;
  am.k = m_Random.Uniform(0.4, 0.55);
  am.sideVector = e1;
  am.kind = BranchKind::AcuteMarginal;
  am.name = "AM";
  rca.candidates.push_back(am);
  Candidate pda;
  pda.at = psiCrux;
  pda.atGuide = true;
  pda.k = m_Random.Uniform(0.65, 0.8);
  pda.targetRadius = m_Random.Uniform(1.05, 1.3);
  pda.sideVector = e1;
  pda.kind = BranchKind::Posterior;
  pda.name = "PDA";
  pda.continuationName = "PLB";
  rca.candidates.push_back(pda);

  AddSmallBranches(rca, 0, 12, e1);
  const double R = m_Random.Uniform(1.85, 2.1);
  GrowVessel(rca, -1, -1, start, heading, R, 0, 0, false, 0);
}

void
Grower::GrowRandom()
{
  const double theta = m_Random.Uniform(0.6, 1.2);
  const double phi = m_Random.Uniform(-Pi, Pi);
  const Eigen::Vector3d start = m_Surface.At(theta, phi);
  const Eigen::Vector3d n = m_Surface.Normal(start);
  const Eigen::Vector3d towardApex = m_Surface.Tangential(start, m_Surface.Axis(0));
  const Eigen::Vector3d heading = Turn(towardApex, n, m_Random.Uniform(-1.3, 1.3));
  const double R = m_Random.Uniform(1.6, 2.3);
  VesselPlan plan;
  plan.name = SubName("");
  plan.length = m_Random.Uniform(90, 140);
  plan.terminalRadius = m_Random.Uniform(0.42, 0.55);
  plan.guide = PlaneGuide(start, heading, plan.length + 5);
  plan.guideGain = 0.1;
  plan.candidates = GenericCandidates(R, plan.length);
  GrowVessel(plan, -1, -1, start, heading, R, 0, 0, false, 0);
}

GeneratedTree
Grower::Assemble() const
{
  GeneratedTree tree;
  tree.options = m_Options;
  SceneObject object;
  object.name = "tree";
  object.mu = m_Options.mu;
  std::map<std::string, int> pieces;
  for (const Piece & piece : m_Pieces)
    ++pieces[piece.vessel];
  std::map<std::string, int> counter;
  for (std::size_t i = 0; i < m_Pieces.size(); ++i)
  {
    const Piece & piece = m_Pieces[i];
    TreeSegment segment;
    segment.vessel = piece.vessel;
    segment.name =
      pieces[piece.vessel] == 1 ? piece.vessel : piece.vessel + "-" + std::to_string(++counter[piece.vessel]);
    segment.parent = piece.parent;
    segment.sideBranch = piece.side;
    segment.generation = piece.generation;
    segment.order = piece.order;
    segment.branchAngleDeg = piece.angleDeg;
    segment.startRadius = piece.radii.front();
    segment.endRadius = piece.radii.back();

    CylinderSpec cylinder;
    cylinder.name = segment.name;
    cylinder.trajectory.type = TrajectorySpec::Type::Centreline;
    cylinder.trajectory.points = piece.points;
    cylinder.trajectory.pointRadii = piece.radii;
    cylinder.radiusFromPoints = true;
    const std::vector<double> arc = CentrelineArcLengths(cylinder.trajectory);
    segment.length = arc.back();
    if (piece.parent >= 0)
    {
      const TreeSegment & parent = tree.segments[piece.parent];
      segment.parentPoint = static_cast<int>(parent.pointDistances.size()) - 1;
      segment.parentDistance = parent.length;
      segment.distanceFromRoot = parent.distanceFromRoot + parent.length;
      tree.segments[piece.parent].children.push_back(static_cast<int>(i));
    }
    for (double z : arc)
      segment.pointDistances.push_back(segment.distanceFromRoot + z);
    object.cylinders.push_back(std::move(cylinder));
    tree.segments.push_back(std::move(segment));
  }
  // Continuation first among the children.
  for (TreeSegment & segment : tree.segments)
  {
    std::stable_sort(segment.children.begin(),
                     segment.children.end(),
                     [&](int a, int b) { return !tree.segments[a].sideBranch && tree.segments[b].sideBranch; });
  }
  tree.scene.objects.push_back(std::move(object));
  return tree;
}

} // namespace

TreePreset
ParseTreePreset(const std::string & text)
{
  if (text == "lca")
    return TreePreset::Lca;
  if (text == "rca")
    return TreePreset::Rca;
  if (text == "random")
    return TreePreset::Random;
  throw std::invalid_argument("preset: expected lca, rca or random, got '" + text + "'");
}

const char *
ToString(TreePreset preset)
{
  switch (preset)
  {
    case TreePreset::Lca:
      return "lca";
    case TreePreset::Rca:
      return "rca";
    case TreePreset::Random:
      return "random";
  }
  return "?";
}

double
JunctionNeighbourhood(double parentEndRadius)
{
  return 4 * parentEndRadius + 2;
}

std::vector<double>
CentrelineArcLengths(const TrajectorySpec & spec)
{
  const auto trajectory = MakeTrajectory(spec);
  const std::vector<double> breaks = trajectory->Breakpoints();
  // 5-point Gauss–Legendre on each half of each span.
  static const double x[5] = { -0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640 };
  static const double w[5] = {
    0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665, 0.2369268850561891
  };
  std::vector<double> arc { 0.0 };
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k)
  {
    double length = 0;
    for (int half = 0; half < 2; ++half)
    {
      const double a = breaks[k] + (breaks[k + 1] - breaks[k]) * half / 2;
      const double b = breaks[k] + (breaks[k + 1] - breaks[k]) * (half + 1) / 2;
      for (int i = 0; i < 5; ++i)
      {
        const double u = 0.5 * (a + b) + 0.5 * (b - a) * x[i];
        length += 0.5 * (b - a) * w[i] * trajectory->Derivative(u).norm();
      }
    }
    arc.push_back(arc.back() + length);
  }
  return arc;
}

GeneratedTree
GenerateTree(const TreeGeneratorOptions & options)
{
  using Ranges = TreeGeneratorRanges;
  RequireInRange("murray exponent", options.murrayExponent, Ranges::MurrayExponent(), "a number");
  RequireInRange("tortuosity", options.tortuosity, Ranges::Tortuosity(), "a number");
  RequireInRange("minimum radius", options.minimumRadius, Ranges::MinimumRadius(), "a number");
  RequireInRange("maximum depth", options.maximumDepth, Ranges::MaximumDepth(), "a number");
  RequireInRange("surface offset", options.surfaceOffset, Ranges::SurfaceOffset(), "a number");
  options.heart.Validate("heart");
  RequireInRange("mu", options.mu, Ranges::Mu(), "a number");
  Grower grower(options);
  switch (options.preset)
  {
    case TreePreset::Lca:
      grower.GrowLca();
      break;
    case TreePreset::Rca:
      grower.GrowRca();
      break;
    case TreePreset::Random:
      grower.GrowRandom();
      break;
  }
  return grower.Assemble();
}

nlohmann::ordered_json
TopologyToJson(const GeneratedTree & tree)
{
  using nlohmann::ordered_json;
  ordered_json segments = ordered_json::array();
  for (const TreeSegment & s : tree.segments)
  {
    ordered_json j;
    j["name"] = s.name;
    j["vessel"] = s.vessel;
    j["parent"] = s.parent;
    j["parent_name"] = s.parent >= 0 ? ordered_json(tree.segments[s.parent].name) : ordered_json(nullptr);
    j["children"] = s.children;
    j["parent_point"] = s.parentPoint;
    j["parent_distance"] = s.parentDistance;
    j["side_branch"] = s.sideBranch;
    j["generation"] = s.generation;
    j["order"] = s.order;
    j["branch_angle_deg"] = s.branchAngleDeg;
    j["start_radius"] = s.startRadius;
    j["end_radius"] = s.endRadius;
    j["length"] = s.length;
    j["distance_from_root"] = s.distanceFromRoot;
    j["point_distances"] = s.pointDistances;
    segments.push_back(std::move(j));
  }
  ordered_json document;
  document["format"] = "vesseldrr-tree-topology/1";
  document["preset"] = ToString(tree.options.preset);
  document["seed"] = tree.options.seed;
  document["murray_exponent"] = tree.options.murrayExponent;
  document["segments"] = std::move(segments);
  return document;
}

} // namespace vdrr
