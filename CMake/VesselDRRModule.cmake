# vdrr_add_module(NAME <target> SOURCES ... [PUBLIC_DEPENDS ...] [PRIVATE_DEPENDS ...])
# One library per module, ITK style: Modules/<Group>/<Module>/{include,src,test}.
function(vdrr_add_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;PUBLIC_DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(${M_NAME} ${M_SOURCES})
  add_library(VesselDRR::${M_NAME} ALIAS ${M_NAME})
  target_include_directories(${M_NAME} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/VesselDRR>)
  target_link_libraries(${M_NAME} PUBLIC ${M_PUBLIC_DEPENDS} PRIVATE ${M_PRIVATE_DEPENDS})
  target_compile_options(${M_NAME} PRIVATE -Wall -Wextra -Wpedantic)
  set_target_properties(${M_NAME} PROPERTIES EXPORT_NAME ${M_NAME})
  install(TARGETS ${M_NAME} EXPORT VesselDRRTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/VesselDRR)
endfunction()

# vdrr_add_gtest(NAME <exe> SOURCES ... LIBS ...): a GoogleTest executable registered with ctest.
function(vdrr_add_gtest)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT VesselDRR_BUILD_TESTING)
    return()
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_options(${T_NAME} PRIVATE -Wall -Wextra)
  target_compile_definitions(${T_NAME} PRIVATE
    VDRR_DATA_DIR="${PROJECT_SOURCE_DIR}/Data"
    VDRR_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/Testing/Data")
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()
