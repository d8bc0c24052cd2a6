# Stages in data-flow order; each folder's CMakeLists.txt is one sherd_stage() call.
foreach(stage IN ITEMS sherd/base sherd/fracture sherd/mesh sherd/shell sherd/puzzle sherd/search sherd/scad
                       sherd/render sherd/verify sherd/report sherd/viewer sherd/print sherd/pipeline sherd/batch app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
