#ifndef vdrrContrastMixing_h
#define vdrrContrastMixing_h

#include "vdrrScene.h"

#include <cstdint>

namespace vdrr
{

/** Inhomogeneous filling: contrast injected through a catheter does not mix evenly with the blood
 * in the few centimetres of a coronary artery it crosses before the image is taken. It streams, in
 * layers of opacified and unopacified blood, and each side branch draws blood diluted by its own
 * share of unopacified inflow, so a real vessel's density varies along it and between branches
 * where a synthetic one is evenly filled.
 *
 * Modelled, without a flow model, as a smooth random multiplier of each vessel's iodine along it:
 * m(z) = 1 − amplitude·u(z), u in [0, 1], where u is a third the branch's own dilution (uniform
 * per cylinder) and two thirds a sum of three cosines along the vessel (wavelengths 4–20 mm, random
 * phases and weights), scaled into [0, 1]. Each cylinder draws from `seed` and its own index, so
 * the pattern is the same in every view of a frame and in every frame of a run (streaming lines
 * that do not move with time: a simplification), and a tree's other cylinders do not change it.
 * The multiplier is sampled every `step` mm at most along the cylinder (knots of its μ scale
 * profile, along distance) and multiplies a μ scale the cylinder already has (a bolus). The scene is
 * taken by value: a frame's freshly filled scene is moved through, not copied, also when the
 * amplitude is 0 and it comes back as it was. */
Scene ApplyContrastMixing(Scene scene, double amplitude, std::uint64_t seed, double step = 1.0);

} // namespace vdrr

#endif
