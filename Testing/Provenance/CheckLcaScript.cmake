# The frozen provenance script Data/Scenes/make_lca_scene.py still writes the committed LCA scene
# and its three views files byte for byte. -DPYTHON, -DSCRIPT, -DDATA (the Data folder), -DOUT.
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
execute_process(COMMAND "${PYTHON}" "${SCRIPT}" -o "${OUT}/lca.scene.json" --views-dir "${OUT}"
  RESULT_VARIABLE status ERROR_VARIABLE errors)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "make_lca_scene.py failed (${status}): ${errors}")
endif()
foreach(pair "lca.scene.json:Scenes" "lca-biplane.views.json:Views" "lca-rotational-8.views.json:Views"
    "lca-small.views.json:Views")
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 name)
  list(GET parts 1 folder)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${OUT}/${name}" "${DATA}/${folder}/${name}"
    RESULT_VARIABLE different)
  if(different)
    message(FATAL_ERROR "make_lca_scene.py no longer writes Data/${folder}/${name}")
  endif()
endforeach()
message(STATUS "make_lca_scene.py writes the four committed files byte for byte")
