// Renders the thorax phantom as an angiogram-like background for looking at (not a ctest test):
//   vdrrThoraxPhantomLook OUTDIR [SEED] [SPACING_MM]
// PA, LAO 30 and RAO 30 CRA 20 at SID 1100, SOD 750, 512² pixels (0.3 mm by default), through a
// monochromatic approximation I = exp(−(0.2·t_soft + 0.4·t_bone)) (t in g/cm²), shown as
// log-intensity windowed to the 0.5–99.5 % range as a clinical XA frame is displayed.
#include "vdrrThoraxPhantom.h"

#include "itkImageFileWriter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <string>

int
main(int argc, char * argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: " << argv[0] << " OUTDIR [SEED] [SPACING_MM]\n";
    return 1;
  }
  const std::string outDir = argv[1];
  vdrr::ThoraxOptions options;
  if (argc > 2)
  {
    options.seed = std::stoull(argv[2]);
  }
  const double spacing = argc > 3 ? std::stod(argv[3]) : 0.3;
  vdrr::ThoraxPhantom phantom(options);
  std::cout << "bone scene: " << phantom.CompiledBoneScene().Cylinders().size() << " cylinders, "
            << phantom.CompiledBoneScene().Sections().size() << " sections\n";

  vdrr::DetectorSpec detector;
  detector.size = { 512, 512 };
  detector.spacing = Eigen::Vector2d(spacing, spacing);
  struct Named
  {
    std::string name;
    double primary, secondary;
  };
  const Named views[] = { { "pa", 0, 0 }, { "lao30", 30, 0 }, { "rao30cra20", -30, 20 } };
  for (const Named & n : views)
  {
    vdrr::ProjectionGeometry geometry;
    geometry.AddView(
      vdrr::ProjectionView::FromCArm(n.name, vdrr::CArmAngles { n.primary, n.secondary, 1100, 750 }, detector));
    const auto start = std::chrono::steady_clock::now();
    const auto images = phantom.Project(geometry);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const float * soft = images[0]->GetBufferPointer();
    const float * bone = images[1]->GetBufferPointer();
    const std::size_t pixels = 512 * 512;
    std::vector<double> logI(pixels);
    for (std::size_t p = 0; p < pixels; ++p)
    {
      logI[p] = -(0.2 * soft[p] + 0.4 * bone[p]);
    }
    std::vector<double> sorted = logI;
    std::sort(sorted.begin(), sorted.end());
    const double lo = sorted[pixels / 200], hi = sorted[pixels - 1 - pixels / 200];
    using PngImage = itk::Image<unsigned char, 2>;
    auto png = PngImage::New();
    PngImage::RegionType region;
    region.SetSize({ { 512, 512 } });
    png->SetRegions(region);
    png->Allocate();
    for (std::size_t p = 0; p < pixels; ++p)
    {
      png->GetBufferPointer()[p] =
        static_cast<unsigned char>(std::clamp(255 * (logI[p] - lo) / (hi - lo), 0.0, 255.0) + 0.5);
    }
    auto writer = itk::ImageFileWriter<PngImage>::New();
    writer->SetInput(png);
    writer->SetFileName(outDir + "/thorax-" + n.name + ".png");
    writer->Update();
    const std::size_t centre = 256 * 512 + 256;
    std::cout << n.name << ": " << seconds << " s; centre soft " << soft[centre] << " g/cm2, bone " << bone[centre]
              << " g/cm2; window log I [" << lo << ", " << hi << "]\n";
  }
  return 0;
}
