#include "vdrrRegistrationCase.h"

#include "vdrrAngiogramSequenceRenderer.h"
#include "vdrrPortableRandom.h"
#include "vdrrSceneTransform.h"
#include "vdrrTreeGenerator.h"

#include <cmath>

namespace vdrr
{

namespace
{

constexpr double Pi = 3.14159265358979323846;

ProjectionView
RandomView(PortableRandom & random, double primaryDeg, const DetectorSpec & detector)
{
  CArmAngles angles;
  angles.primaryDeg = primaryDeg;
  angles.secondaryDeg = random.Uniform(-35, 35);
  angles.sid = random.Uniform(950, 1200);
  angles.sod = random.Uniform(700, 800);
  return ProjectionView::FromCArm(CArmViewName(angles), angles, detector);
}

Eigen::Vector3d
RandomDirection(PortableRandom & random)
{
  Eigen::Vector3d d(random.Normal(), random.Normal(), random.Normal());
  return d.normalized();
}

cv::Mat
ToMat(const AngiogramRenderer::DisplayImageType * image)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  const cv::Mat view(static_cast<int>(size[1]),
                     static_cast<int>(size[0]),
                     CV_8U,
                     const_cast<unsigned char *>(image->GetBufferPointer()));
  return view.clone();
}

} // namespace

RegistrationCase
MakeRegistrationCase(unsigned index, const RegistrationCaseOptions & options)
{
  PortableRandom random(options.seed * 1000003ULL + index);
  RegistrationCase c;
  TreeGeneratorOptions tree;
  tree.preset = index % 2 == 0 ? TreePreset::Lca : TreePreset::Rca;
  tree.seed = 1 + index / 2;
  c.truth = GenerateTree(tree).scene;

  const double first = random.Uniform(-45, 60);
  c.views.AddView(RandomView(random, first, options.detector));
  if (options.views >= 2)
  {
    const double apart = random.Uniform(60, 110);
    const double second = first > 7.5 ? first - apart : first + apart;
    c.views.AddView(RandomView(random, second, options.detector));
  }
  c.name = std::string(ToString(tree.preset)) + "-" + std::to_string(tree.seed);
  for (std::size_t v = 0; v < c.views.NumberOfViews(); ++v)
  {
    c.name += "_" + c.views.View(v).Name();
  }

  // The offset: a rotation about the tree's centre and a translation.
  const Eigen::Vector3d centre = SceneCentre(c.truth);
  const double angle = random.Uniform(0, options.maxRotationDeg) * Pi / 180;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, RandomDirection(random)).toRotationMatrix();
  const Eigen::Vector3d t = random.Uniform(0, options.maxOffsetMm) * RandomDirection(random);
  Eigen::Matrix4d offset = Eigen::Matrix4d::Identity();
  offset.topLeftCorner<3, 3>() = R;
  offset.topRightCorner<3, 1>() = centre - R * centre + t;
  c.start = SimilarityTransformedScene(c.truth, offset);
  c.answer = offset.inverse();

  AngiogramSettings imaging = options.imaging;
  imaging.labels = false;
  imaging.seed = static_cast<std::uint32_t>(1 + index);
  const AngiogramSequenceRenderer renderer(imaging, c.views);
  const AngiogramSequence sequence = renderer.Render(c.truth);
  for (const auto & displayed : sequence.frames.front().images)
  {
    c.frames.push_back(ToMat(displayed.image));
  }
  return c;
}

} // namespace vdrr
