#pragma once

/** The revision of what the angiogram renderer makes of unchanged settings.
 *
 * A dataset's `done` markers record it, so a rerun after a change to the renderer's output (a new
 * phantom, a different noise model, a fixed bug that moves pixels) renders its items again instead
 * of keeping images that the current code would not make. Raise it in the commit that changes the
 * images of existing settings; a change that only adds settings (whose defaults keep the old images)
 * leaves it alone. The sample angiograms of Data/Angiograms are regenerated in the same commit.
 */
namespace vdrr
{

/** 1: the renderer as of the dataset runs' first release (the thorax texture on its coarse grid).
 * 2: the generator's dense, named trees (issue 11): a generated tree of a given seed is another tree,
 * and its items carry a segment map.
 * 3: the thorax at one ray per pixel (anatomy.supersampling), the spectrum's exponentials by
 * AttenuationExp, the scatter's and the unsharp mask's wide blurs by WideGaussian and the detector
 * blur by PointSpreadBlur: a sample frame's pixels move by 0.23 grey levels on average.
 * 4: the thorax's waisted vertebral bodies with rounded rims, tapering processes and ribs whose bone
 * fades toward the cartilage, and the lungs' vessel markings (issue 10); and the generator's side
 * branches winding as ARCADE's (issue 11), which changed generated trees without raising it. */
constexpr int AngiogramRendererRevision = 4;

} // namespace vdrr
