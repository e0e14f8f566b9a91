#ifndef vdrrProjectorFactory_h
#define vdrrProjectorFactory_h

#include "vdrrProjector.h"
#include "vdrrProjectorParameters.h"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace vdrr
{

/** \class ProjectorFactory
 * \brief Makes a Projector by name ("point", "exact", "voxel", ...) from a ProjectorParameters set.
 *
 * The one place that knows which projectors exist, so that the applications, the angiogram
 * renderer and the thorax phantom name a projector instead of including it, and a new projector (a
 * GPU one, say) is its own files plus one Register() call: the library's own projectors are
 * registered when the registry is first used (vdrrProjectorFactory.cxx); a projector elsewhere
 * (another module, a test) registers itself with one call before it is first created.
 */
class ProjectorFactory
{
public:
  using Creator = std::function<Projector::Pointer(const ProjectorParameters &)>;

  /** Adds (or replaces) the projector called `name`. */
  static void Register(const std::string & name, Creator creator);

  /** The projector called `name` with `parameters` (those it does not read are ignored). Throws
   * std::invalid_argument naming the known projectors when there is none by that name. */
  static Projector::Pointer Create(const std::string & name, const ProjectorParameters & parameters = {});

  /** The registered names, sorted. */
  static std::vector<std::string> Names();

private:
  static std::map<std::string, Creator> & Registry();
};

} // namespace vdrr

#endif
