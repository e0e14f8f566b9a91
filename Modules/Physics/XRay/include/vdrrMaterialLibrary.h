#ifndef vdrrMaterialLibrary_h
#define vdrrMaterialLibrary_h

#include "vdrrMaterials.h"

#include <string>
#include <vector>

namespace vdrr
{

/** \class MaterialLibrary
 * \brief Materials by name, each with its mass attenuation table (μ/ρ of photon energy): where the
 * physics looks up the materials a scene's objects name.
 *
 * The far end of the material seam: an object names its material (SceneObject::material), the
 * projectors emit one line-integral stack per name (CompiledScene::Materials(),
 * VesselProjectionImageFilter's material stacks), and PolychromaticTransmissionImageFilter and
 * PolychromaticModel look each name up here. The built-ins are the NIST materials of vdrrMaterials.h
 * under their ToString() names (water, blood, soft_tissue, cortical_bone, iodine, aluminium,
 * copper, air), with the same tables, so a built-in gives MassAttenuation(Material, E) to the last
 * bit. A new material is one Register() call (or, for a new built-in, one more entry in the
 * Material enum's table in vdrrMaterials.cxx); nothing in the projectors or the physics changes.
 *
 * A name means one table for the life of the process: tables handed out stay valid, and
 * registering a different table under a known name is refused. Safe to use from several threads.
 */
class MaterialLibrary
{
public:
  /** Adds the material `name` (IsMaterialName) with a copy of `table`: at least two energies in keV,
   * positive and non-decreasing, an absorption edge as two equal energies (below-edge value first,
   * as LogLogInterpolate reads it), no energy more than twice; μ/ρ in cm²/g, finite and positive.
   * Registering the same table again is allowed (and does nothing). Throws vdrr::InputError
   * (field "material") for a bad name, a bad table, or a name already holding another table. */
  static void Register(const std::string & name, const AttenuationTable & table);

  /** Whether `name` is a built-in or registered material. */
  static bool Contains(const std::string & name);

  /** The table of `name`, valid for the life of the process. Throws vdrr::InputError (field
   * "material") naming the known materials when there is none by that name. */
  static AttenuationTable Table(const std::string & name);

  /** μ/ρ of `name` in cm²/g at a photon energy in keV, log–log interpolated in its table
   * (LogLogInterpolate). Throws vdrr::InputError (field "energy_keV") for an energy outside the
   * table, or NaN, and as Table() for an unknown name. */
  static double MassAttenuation(const std::string & name, double energyKeV);

  /** The known names, sorted. */
  static std::vector<std::string> Names();
};

} // namespace vdrr

#endif
