# Filtering/Projection: the projectors (integrators) and the ITK filter that drives them:
# VesselProjectionImageFilter produces the projection stack of line integrals for every view of a
# ProjectionGeometry; PointSamplingProjector is the seed method (Documentation/Method.md §5–7), ExactProjector the
# analytic one (§8: RayIntegrator per ray, a candidate search per tile, DetectorBandSchedule over
# threads), VoxelProjector the baseline. ProjectorFactory makes any of them by name.
vdrr_add_module(NAME VesselDRRProjectors
  SOURCES
    src/vdrrPointSamplingProjector.cxx
    src/vdrrSceneMembership.cxx
    src/vdrrSceneVoxelizer.cxx
    src/vdrrVoxelProjector.cxx
    src/vdrrSplatter.cxx
    src/vdrrVesselProjectionImageFilter.cxx
    src/vdrrIntensity.cxx
    src/vdrrProjectionErrors.cxx
    src/vdrrExactProjector.cxx
    src/vdrrRayIntegrator.cxx
    src/vdrrDetectorTiles.cxx
    src/vdrrDetectorBandSchedule.cxx
    src/vdrrProjectorFactory.cxx
    src/vdrrSectionBvh.cxx
    src/vdrrRaySection.cxx
  PUBLIC_DEPENDS VesselDRRGeometry VesselDRRProjection ${ITK_LIBRARIES})
# The exact projector's ray–section test (and the files of its per-ray arithmetic: the integrator
# and the tiles' footprints) and the splatter's block projection vectorise only when
# std::sqrt need not set errno, and must round the same in every lane and instruction set (no fused
# multiply-add contraction): sections sharing a plane agree on its crossing to the last bit, and an
# image does not depend on which instruction set the machine has.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/vdrrRaySection.cxx src/vdrrExactProjector.cxx src/vdrrRayIntegrator.cxx
    src/vdrrDetectorTiles.cxx
    PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
  # The splat also floors eight doubles at once: GCC makes one rounding instruction of the lanes'
  # std::floor only where it need not keep the inexact flag (nothing here reads the flags; the
  # results are the same IEEE ones).
  set_source_files_properties(src/vdrrSplatter.cxx
    PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
endif()
if(VesselDRR_BUILD_TESTING)
  add_subdirectory(test)
endif()
