#include "vdrrVesselImageMetric.h"

#include "vdrrExactProjector.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace vdrr
{

void
VesselImageMetric::SetTree(const CompiledScene * tree, const Eigen::Matrix4d & initial)
{
  m_Tree = tree;
  m_Initial = initial;
  this->Modified();
}

cv::Mat
VesselImageMetric::VesselSignal(const cv::Mat & frame, unsigned factor, double vesselPixels)
{
  cv::Mat grey;
  frame.convertTo(grey, CV_32F, frame.depth() == CV_16U ? 1.0 / 65535 : 1.0 / 255);
  if (factor > 1)
  {
    cv::resize(grey,
               grey,
               cv::Size(frame.cols / static_cast<int>(factor), frame.rows / static_cast<int>(factor)),
               0,
               0,
               cv::INTER_AREA);
  }
  // The closing fills every dark structure narrower than the element: the background the
  // vessels darken; less the frame, their darkening.
  const int side = 2 * static_cast<int>(std::ceil(0.5 * vesselPixels / factor)) + 1;
  const cv::Mat element = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(side, side));
  cv::Mat signal;
  cv::morphologyEx(grey, signal, cv::MORPH_BLACKHAT, element);
  return signal;
}

namespace
{

/** Sobel's derivatives of `image` along u and v, inside `roi` (views of the whole image's
 * derivatives, so that the roi's border pixels see their outside neighbours). */
std::array<cv::Mat, 2>
Gradients(const cv::Mat & image, const cv::Rect & roi)
{
  std::array<cv::Mat, 2> gradients;
  for (int k = 0; k < 2; ++k)
  {
    cv::Mat d;
    cv::Sobel(image, d, CV_32F, k == 0 ? 1 : 0, k == 0 ? 0 : 1);
    gradients[k] = d(roi);
  }
  return gradients;
}

/** A roi's pixels as a vector, rows in order. */
std::vector<float>
Pixels(const cv::Mat & roi)
{
  const cv::Mat inside = roi.clone();
  return std::vector<float>(inside.begin<float>(), inside.end<float>());
}

/** `values` less their mean, divided by their norm (all 0 if they are all equal). */
void
Centre(std::vector<float> & values)
{
  double mean = 0;
  for (const float x : values)
    mean += x;
  mean /= static_cast<double>(std::max<std::size_t>(1, values.size()));
  double norm = 0;
  for (float & x : values)
  {
    x = static_cast<float>(x - mean);
    norm += static_cast<double>(x) * x;
  }
  norm = std::sqrt(norm);
  for (float & x : values)
    x = static_cast<float>(norm > 0 ? x / norm : 0.0);
}

/** The normalised cross-correlation of the pixels of `values` (rows in order) with `centred`
 * (Centre's: mean 0, norm 1). */
double
CorrelationWithCentred(const cv::Mat & values, const std::vector<float> & centred)
{
  double sum = 0, sum2 = 0, cross = 0;
  std::size_t i = 0;
  for (int y = 0; y < values.rows; ++y)
  {
    const float * row = values.ptr<float>(y);
    for (int x = 0; x < values.cols; ++x, ++i)
    {
      sum += row[x];
      sum2 += static_cast<double>(row[x]) * row[x];
      cross += static_cast<double>(row[x]) * centred[i];
    }
  }
  // The centred vector has mean 0 and norm 1, so Σ(x − x̄)·c = Σ x·c.
  const double variance = sum2 - sum * sum / static_cast<double>(std::max<std::size_t>(1, i));
  return variance > 0 ? cross / std::sqrt(variance) : 0.0;
}

} // namespace

void
VesselImageMetric::AddView(const ProjectionView & view, const cv::Mat & frame, unsigned factor)
{
  DetectorSpec detector = view.Detector();
  if (factor < 1 || detector.size[0] % factor != 0 || detector.size[1] % factor != 0)
  {
    factor = 1; // (a coarse pixel is a whole number of fine ones, or the grids would not align)
  }
  detector.size = { detector.size[0] / factor, detector.size[1] / factor };
  detector.spacing = Eigen::Vector2d(detector.spacing[0] * factor, detector.spacing[1] * factor);
  View v;
  // The same plane and centre: a coarse pixel's centre is the centre of the fine pixels it averages.
  const Eigen::Vector3d centre = view.DetectorCentre();
  const Eigen::Vector3d origin = centre - 0.5 * (detector.size[0] - 1.0) * detector.spacing[0] * view.UAxis() -
                                 0.5 * (detector.size[1] - 1.0) * detector.spacing[1] * view.VAxis();
  v.view = ProjectionView::FromExplicit(view.Name(), view.Source(), origin, view.UAxis(), view.VAxis(), detector);
  // The vessels of a heart-sized tree are at most about 5 mm wide, magnified 1.5 to 1.8 times.
  const double widest = 10.0 / view.Detector().spacing[0];
  const cv::Mat signal = VesselSignal(frame, factor, widest);
  if (static_cast<unsigned>(signal.cols) != detector.size[0] || static_cast<unsigned>(signal.rows) != detector.size[1])
  {
    throw std::invalid_argument("VesselImageMetric: the frame of view " + view.Name() + " is not its detector's size");
  }
  // A band along the border is left out: collimator blades, the field's edge and an export's
  // mask darken it as vessels do (the vessel maps leave it out too).
  const int band = std::max(2, static_cast<int>(std::lround(0.04 * std::min(signal.cols, signal.rows))));
  v.roi = cv::Rect(band, band, signal.cols - 2 * band, signal.rows - 2 * band);
  const std::array<cv::Mat, 2> gradients = Gradients(signal, v.roi);
  for (int k = 0; k < 2; ++k)
  {
    v.gradients[k] = Pixels(gradients[k]);
    Centre(v.gradients[k]);
  }
  m_Views.push_back(std::move(v));
  this->Modified();
}

void
VesselImageMetric::Initialize()
{
  InitializeTransform();
  if (m_Tree == nullptr || m_Views.empty())
  {
    itkExceptionMacro("no tree or no views");
  }
  if (m_Projector.IsNull())
  {
    m_Projector = ExactProjector::New();
  }
}

double
VesselImageMetric::Correlation(const View & v, const cv::Mat & lineIntegrals, double blur, double response)
{
  // What the frame shows of the tree: (1 − e^(−k·∫μ))/k, between the line integral itself (k → 0,
  // a logarithmic display) and the attenuation (k = 1, a linear one), blurred as the frame is.
  cv::Mat model;
  if (response > 0)
  {
    cv::exp(-response * lineIntegrals, model);
    model = (1 - model) / response;
  }
  else
  {
    model = lineIntegrals.clone();
  }
  if (blur > 0)
  {
    cv::GaussianBlur(model, model, cv::Size(0, 0), blur);
  }
  // Gradient correlation: the mean of the two derivatives' correlations.
  const std::array<cv::Mat, 2> gradients = Gradients(model, v.roi);
  return 0.5 *
         (CorrelationWithCentred(gradients[0], v.gradients[0]) + CorrelationWithCentred(gradients[1], v.gradients[1]));
}

void
VesselImageMetric::Render(const Eigen::Matrix4d & m) const
{
  // The tree at pose M seen by a view is the tree as given seen by the view moved by M⁻¹; M = A·x + t
  // with A = s·R (a similarity): the source and the detector's origin go to A⁻¹(p − t), its axes to
  // Rᵀ·u, its pixels shrink by s (and the line integrals by s: a scale near 1 barely changes them).
  const Eigen::Matrix3d a = m.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = m.topRightCorner<3, 1>();
  const double s = std::cbrt(a.determinant());
  const Eigen::Matrix3d inverse = a.inverse();
  const Eigen::Matrix3d rotationT = (a / s).transpose();
  ProjectionGeometry moved;
  std::size_t pixels = 0;
  for (const View & v : m_Views)
  {
    DetectorSpec detector = v.view.Detector();
    detector.spacing /= s;
    moved.AddView(ProjectionView::FromExplicit(v.view.Name(),
                                               inverse * (v.view.Source() - t),
                                               inverse * (v.view.DetectorOrigin() - t),
                                               rotationT * v.view.UAxis(),
                                               rotationT * v.view.VAxis(),
                                               detector));
    pixels += static_cast<std::size_t>(detector.size[0]) * detector.size[1];
  }
  m_Rendered.assign(pixels, 0.0f);
  ProjectionTarget target;
  target.lineIntegrals = m_Rendered.data();
  target.threader = m_Threader;
  m_Projector->Project(*m_Tree, moved, target);
  m_RenderedPose = m;
  ++m_Renders;
}

VesselImageMetric::MeasureType
VesselImageMetric::GetValue() const
{
  if (!WithinBounds())
  {
    return 2; // outside the trust region: far from the centrelines' pose, the correlation no longer tells poses apart
  }
  const Eigen::Matrix4d m = TransformMatrix() * m_Initial;
  const double s = std::cbrt(m.topLeftCorner<3, 3>().determinant());
  if (!(s > 0) || !std::isfinite(s))
  {
    return 2; // not a pose
  }
  // The same pose as the last render (the model's blur and response tried there, one after the
  // other): its line integrals stand.
  if (m_Renders == 0 || m != m_RenderedPose)
  {
    Render(m);
  }
  double correlation = 0;
  std::size_t offset = 0;
  for (const View & v : m_Views)
  {
    const int columns = static_cast<int>(v.view.Detector().size[0]);
    const int rows = static_cast<int>(v.view.Detector().size[1]);
    correlation += Correlation(v, cv::Mat(rows, columns, CV_32F, m_Rendered.data() + offset), m_Blur, m_Response);
    offset += static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows);
  }
  return 1 - correlation / static_cast<double>(m_Views.size());
}

void
VesselImageMetric::GetDerivative(DerivativeType &) const
{
  itkExceptionMacro("VesselImageMetric has no derivative: use a derivative-free optimiser");
}

void
VesselImageMetric::GetValueAndDerivative(MeasureType &, DerivativeType &) const
{
  itkExceptionMacro("VesselImageMetric has no derivative: use a derivative-free optimiser");
}

} // namespace vdrr
