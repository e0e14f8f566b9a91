#include "vdrrProjectorFactory.h"

#include "vdrrExactProjector.h"
#include "vdrrPointSamplingProjector.h"
#include "vdrrVoxelProjector.h"

#include <mutex>
#include <stdexcept>

namespace vdrr
{

namespace
{
std::mutex registryMutex;
} // namespace

std::map<std::string, ProjectorFactory::Creator> &
ProjectorFactory::Registry()
{
  // The library's own projectors, registered here rather than by static objects in their own files:
  // this is a static library, whose linker would drop a file nothing else refers to.
  static std::map<std::string, Creator> registry { { "point", &PointSamplingProjector::Create },
                                                   { "exact", &ExactProjector::Create },
                                                   { "voxel", &VoxelProjector::Create } };
  return registry;
}

void
ProjectorFactory::Register(const std::string & name, Creator creator)
{
  const std::lock_guard<std::mutex> lock(registryMutex);
  Registry()[name] = std::move(creator);
}

Projector::Pointer
ProjectorFactory::Create(const std::string & name, const ProjectorParameters & parameters)
{
  Creator creator;
  {
    const std::lock_guard<std::mutex> lock(registryMutex);
    const auto found = Registry().find(name);
    if (found != Registry().end())
    {
      creator = found->second;
    }
  }
  if (!creator)
  {
    std::string known;
    for (const std::string & n : Names())
    {
      known += (known.empty() ? "" : ", ") + n;
    }
    throw std::invalid_argument("unknown projector '" + name + "' (known: " + known + ")");
  }
  return creator(parameters);
}

std::vector<std::string>
ProjectorFactory::Names()
{
  const std::lock_guard<std::mutex> lock(registryMutex);
  std::vector<std::string> names;
  for (const auto & entry : Registry())
  {
    names.push_back(entry.first);
  }
  return names;
}

} // namespace vdrr
