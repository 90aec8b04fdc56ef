add_library(guidesim_io png.cpp mesh.cpp mesh_isolation.cpp image_diff.cpp frame_writer.cpp video.cpp)
# Mesh files through assimp, convex hulls through qhull's reentrant C library (Debian
# libqhull-dev ships libqhull_r.so, libqhullcpp.so/.a and static variants; the C API is enough).
target_link_libraries(guidesim_io PUBLIC guidesim_math
  PRIVATE PNG::PNG Threads::Threads assimp::assimp Qhull::qhull_r guidesim_warnings)
