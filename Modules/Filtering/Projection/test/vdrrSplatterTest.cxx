// The splatter has several ways of adding a droplet's footprint to an image: windows of 2 × 2 or
// 4 × 4 pixels (SplatWindow), runs of 2 × 2 windows eight or four droplets at a time (SplatGroup),
// and pixel by pixel (SplatPixels) for the droplets the windows do not take. Which one a droplet
// takes depends on the rows of the task that splats it: a band of fewer than four rows has no room
// for a window. The projector's images must not depend on how its rows are split between tasks
// (the thread count), so the ways must agree to the last bit, which these tests check on droplets
// of every kind: footprints of less than a pixel to several pixels, droplets near the source
// (which take the exact footprint bound), behind it, off the detector, on the image's edges, and
// blocks of every length; on droplets in the projector's own order (rows of a lattice), whose runs
// of small footprints the windows take eight or four at a time; and on droplets handed over as
// lattice points (SplatLattice), as the projector does.
#include "vdrrSplatter.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <gtest/gtest.h>
#include <random>
#include <string>

using namespace vdrr;

namespace
{

struct Droplets
{
  std::vector<double> x, y, z;
  std::vector<float> mu;

  void Add(const Eigen::Vector3d & p, float m)
  {
    x.push_back(p.x());
    y.push_back(p.y());
    z.push_back(p.z());
    mu.push_back(m);
  }
};

ProjectionGeometry
Views(unsigned columns, unsigned rows, double spacing)
{
  DetectorSpec detector;
  detector.size = { columns, rows };
  detector.spacing = { spacing, spacing * 1.25 };
  ProjectionGeometry geometry;
  CArmAngles pa;
  geometry.AddView(ProjectionView::FromCArm("PA", pa, detector));
  CArmAngles oblique;
  oblique.primaryDeg = 37;
  oblique.secondaryDeg = -21;
  oblique.sid = 1000;
  oblique.sod = 700;
  geometry.AddView(ProjectionView::FromCArm("LAO37_CAU21", oblique, detector));
  return geometry;
}

/** Droplets around the isocentre, most of them seen by the detector, and a few of each special
 * kind, in a shuffled order (so that the groups of four mix the kinds). */
Droplets
MixedDroplets(const ProjectionGeometry & geometry, unsigned seed)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> around(-12, 12);
  std::uniform_real_distribution<float> mu(0.01f, 0.05f);
  Droplets d;
  for (int n = 0; n < 3000; ++n)
    d.Add({ around(random), around(random), around(random) }, mu(random));
  for (const ProjectionView & view : geometry.Views())
  {
    const Eigen::Vector3d source = view.Source();
    const Eigen::Vector3d towards = (-source).normalized();
    for (double distance : { 0.5, 2.0, 5.0, 30.0 }) // near the source: the exact footprint bound
      d.Add(source + distance * towards + Eigen::Vector3d(around(random), around(random), 0) * 0.01, mu(random));
    d.Add(source - 10 * towards, mu(random));                                                 // behind the source
    d.Add(Eigen::Vector3d(400, 0, 0), mu(random));                                            // far off the detector
    d.Add(view.PixelCentre(0, 0) * 0.7 + source * 0.3, mu(random));                           // on the first pixel
    d.Add(view.PixelCentre(view.Detector().size[0] - 1, 5) * 0.7 + source * 0.3, mu(random)); // last column
  }
  std::vector<std::size_t> order(d.x.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  std::shuffle(order.begin(), order.end(), random);
  Droplets shuffled;
  for (std::size_t i : order)
    shuffled.Add({ d.x[i], d.y[i], d.z[i] }, d.mu[i]);
  return shuffled;
}

/** Every view, splatted in blocks of `block` droplets and bands of `bandRows` rows. */
std::vector<float>
Splat(const Splatter & splatter,
      const ProjectionGeometry & geometry,
      const Droplets & d,
      std::size_t block,
      unsigned bandRows)
{
  const unsigned rows = geometry.View(0).Detector().size[1];
  std::vector<float> image(splatter.PixelsPerView() * geometry.NumberOfViews(), 0.0f);
  for (std::size_t v = 0; v < geometry.NumberOfViews(); ++v)
  {
    for (unsigned begin = 0; begin < rows; begin += bandRows)
    {
      const unsigned end = std::min(rows, begin + bandRows);
      for (std::size_t first = 0; first < d.x.size(); first += block)
      {
        const std::size_t n = std::min(block, d.x.size() - first);
        splatter.SplatBlock(v,
                            d.x.data() + first,
                            d.y.data() + first,
                            d.z.data() + first,
                            d.mu.data() + first,
                            n,
                            image.data() + v * splatter.PixelsPerView(),
                            begin,
                            end);
      }
    }
  }
  return image;
}

bool
BitIdentical(const std::vector<float> & a, const std::vector<float> & b)
{
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

/** Droplets on a lattice of step `delta` in a cube of `side` lattice steps centred on `centre`, in
 * the projector's scan order (x fastest, then y, then z). */
Droplets
LatticeDroplets(const Eigen::Vector3d & centre, double delta, int side)
{
  Droplets d;
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i)
        d.Add(centre + delta * Eigen::Vector3d(i - side / 2, j - side / 2, k - side / 2), 0.02f + 0.001f * (i % 7));
  return d;
}

/** Splat the droplets pixel by pixel (bands of 3 rows leave no room for a window), check that the
 * image is not empty, and that one band, and bands of 4 and 10 rows (windows clipped at their
 * edges), in blocks of each given length, give it to the last bit. */
void
ExpectEveryWayAgrees(const Splatter & splatter,
                     const ProjectionGeometry & geometry,
                     const Droplets & droplets,
                     std::initializer_list<std::size_t> blocks,
                     const std::string & what)
{
  const std::vector<float> pixelByPixel = Splat(splatter, geometry, droplets, Splatter::BlockSize, 3);
  double total = 0;
  for (float value : pixelByPixel)
    total += value;
  EXPECT_GT(total, 0) << what;
  for (unsigned bandRows : { geometry.View(0).Detector().size[1], 4u, 10u })
  {
    for (std::size_t block : blocks)
    {
      EXPECT_TRUE(BitIdentical(Splat(splatter, geometry, droplets, block, bandRows), pixelByPixel))
        << what << ", bands of " << bandRows << " rows, blocks of " << block;
    }
  }
}

} // namespace

TEST(Splatter, WindowsAndPixelByPixelAgreeToTheLastBit)
{
  const ProjectionGeometry geometry = Views(97, 83, 0.3);
  const Droplets droplets = MixedDroplets(geometry, 7);
  // Droplet radii from a fifth of a pixel to about three pixels (at a magnification of 1.5):
  // windows of every size, and footprints too large for one.
  for (double rho : { 0.04, 0.1, 0.2, 0.35, 0.6 })
  {
    // Blocks of every length, down to single droplets (groups padded past the end).
    ExpectEveryWayAgrees(Splatter(geometry, rho, 0.7),
                         geometry,
                         droplets,
                         { Splatter::BlockSize, std::size_t(5), std::size_t(1) },
                         "rho " + std::to_string(rho));
  }
}

TEST(Splatter, LatticeRunsAgreeToo)
{
  const ProjectionGeometry geometry = Views(97, 83, 0.3);
  const ProjectionView & view = geometry.View(0);
  // At the isocentre, and where the windows meet the image's last columns and rows.
  const Eigen::Vector3d corner =
    view.PixelCentre(view.Detector().size[0] - 1, view.Detector().size[1] - 1) * 0.6 + view.Source() * 0.4;
  for (const Eigen::Vector3d & centre : { Eigen::Vector3d(0, 0, 0), corner })
  {
    const Droplets droplets = LatticeDroplets(centre, 0.05, 14);
    // Footprints of one or two pixels (2 × 2 windows, in runs), and of two to four.
    for (double rho : { std::sqrt(3.0) * 0.05, 0.2 })
    {
      ExpectEveryWayAgrees(Splatter(geometry, rho, 0.7),
                           geometry,
                           droplets,
                           { Splatter::BlockSize, std::size_t(13), std::size_t(5) },
                           "rho " + std::to_string(rho));
    }
  }
}

// A detector narrower than a window (fewer than four columns) also takes the pixel-by-pixel way.
TEST(Splatter, NarrowDetectorsAgreeToo)
{
  const ProjectionGeometry geometry = Views(3, 40, 0.3);
  const Droplets droplets = MixedDroplets(geometry, 11);
  const Splatter splatter(geometry, 0.1, 0.7);
  EXPECT_TRUE(BitIdentical(Splat(splatter, geometry, droplets, Splatter::BlockSize, 40),
                           Splat(splatter, geometry, droplets, Splatter::BlockSize, 2)));
}

// The projector hands its droplets over as lattice points (SplatLattice, read eight at a time from
// the array): the same pixels, to the last bit, as their coordinates i·δ, j·δ, k·δ through
// SplatBlock; in no particular order, with droplets near the sources (pixel by pixel with the exact
// bound) among them, and arrays of every length (the last eight droplets incomplete).
TEST(Splatter, LatticeDropletsAgreeWithTheirCoordinates)
{
  const ProjectionGeometry geometry = Views(97, 83, 0.3);
  const double delta = 0.05;
  std::vector<Splatter::LatticeDroplet> lattice;
  for (int k = -7; k < 7; ++k)
    for (int j = -7; j < 7; ++j)
      for (int i = -7; i < 7; ++i)
        lattice.push_back({ i + 3, j - 2, k, 0.02f + 0.001f * static_cast<float>((i + 7) % 5) });
  // Shuffled, so that each lane of eight reads droplets of every coordinate.
  std::mt19937 random(5);
  std::shuffle(lattice.begin(), lattice.end(), random);
  for (const ProjectionView & view : geometry.Views())
  {
    const Eigen::Vector3d towards = (-view.Source()).normalized();
    for (double distance : { 2.0, 30.0 })
    {
      const Eigen::Vector3d x = (view.Source() + distance * towards) / delta;
      const auto at = [](double c) { return static_cast<std::int32_t>(std::lround(c)); };
      lattice.insert(lattice.begin() + static_cast<std::ptrdiff_t>(lattice.size() / 3),
                     { at(x.x()), at(x.y()), at(x.z()), 0.03f });
    }
  }
  Droplets coordinates;
  for (const Splatter::LatticeDroplet & d : lattice)
    coordinates.Add(Eigen::Vector3d(d.i * delta, d.j * delta, d.k * delta), d.mu);

  const unsigned rows = geometry.View(0).Detector().size[1];
  for (double rho : { std::sqrt(3.0) * delta, 0.2 })
  {
    const Splatter splatter(geometry, rho, 0.7);
    const std::vector<float> expected = Splat(splatter, geometry, coordinates, Splatter::BlockSize, 3);
    for (unsigned bandRows : { rows, 4u, 10u })
    {
      for (std::size_t length : { lattice.size(), lattice.size() - 3, std::size_t(5) })
      {
        std::vector<float> image(splatter.PixelsPerView() * geometry.NumberOfViews(), 0.0f);
        std::vector<float> reference(image.size(), 0.0f);
        for (std::size_t v = 0; v < geometry.NumberOfViews(); ++v)
        {
          for (unsigned begin = 0; begin < rows; begin += bandRows)
          {
            const unsigned end = std::min(rows, begin + bandRows);
            splatter.SplatLattice(
              v, lattice.data(), length, delta, image.data() + v * splatter.PixelsPerView(), begin, end);
          }
        }
        if (length == lattice.size())
        {
          EXPECT_TRUE(BitIdentical(image, expected)) << "rho " << rho << ", bands of " << bandRows << " rows";
        }
        else
        {
          Droplets first;
          for (std::size_t n = 0; n < length; ++n)
            first.Add({ coordinates.x[n], coordinates.y[n], coordinates.z[n] }, coordinates.mu[n]);
          EXPECT_TRUE(BitIdentical(image, Splat(splatter, geometry, first, Splatter::BlockSize, 3)))
            << "rho " << rho << ", bands of " << bandRows << " rows, " << length << " droplets";
        }
        double total = 0;
        for (float value : image)
          total += value;
        EXPECT_GT(total, 0) << "rho " << rho << ", " << length << " droplets";
      }
    }
  }
}
