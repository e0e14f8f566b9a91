#ifndef vdrrVesselProjectionImageFilter_h
#define vdrrVesselProjectionImageFilter_h

#include "vdrrGeneralizedCylinder.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrProjector.h"

#include "itkImage.h"
#include "itkImageSource.h"

#include <memory>

namespace vdrr
{

/** \class VesselProjectionImageFilter
 * \brief Renders a scene of generalised cylinders into a projection stack of line integrals.
 *
 * The output is an itk::Image<float, 3> whose index 2 is the view (RTK's convention); its spacing
 * and origin give the detector coordinates (u, v) in mm, centred on the detector (u = v = 0 at the
 * centre of the pixel grid), and spacing 1 along the view axis. Pixel values are p = Σ μ·L
 * (dimensionless). The projector (point sampling, exact, ...) is chosen by the caller; all views
 * are rendered in one pass, with the filter's number of work units, and the result does not depend
 * on that number. Progress is reported through ITK's progress events.
 *
 * All views must share one detector size and spacing, since they form one image.
 */
class VesselProjectionImageFilter : public itk::ImageSource<itk::Image<float, 3>>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(VesselProjectionImageFilter);
  using Self = VesselProjectionImageFilter;
  using Superclass = itk::ImageSource<itk::Image<float, 3>>;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  using OutputImageType = itk::Image<float, 3>;
  itkNewMacro(Self)
  itkTypeMacro(VesselProjectionImageFilter, itk::ImageSource);

  void
  SetScene(std::shared_ptr<const CompiledScene> scene);
  std::shared_ptr<const CompiledScene> GetScene() const { return m_Scene; }

  void
  SetGeometry(const ProjectionGeometry & geometry);
  const ProjectionGeometry & GetGeometry() const { return m_Geometry; }

  itkSetObjectMacro(Projector, Projector);
  itkGetModifiableObjectMacro(Projector, Projector);

protected:
  VesselProjectionImageFilter();
  ~VesselProjectionImageFilter() override = default;

  void
  GenerateOutputInformation() override;
  /** The stack is produced whole: every splat may touch any view. */
  void
  EnlargeOutputRequestedRegion(itk::DataObject * output) override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  std::shared_ptr<const CompiledScene> m_Scene;
  ProjectionGeometry m_Geometry;
  Projector::Pointer m_Projector;
};

} // namespace vdrr

#endif
