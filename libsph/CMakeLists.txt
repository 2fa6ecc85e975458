configure_file(include/sph/core/Version.hpp.in ${CMAKE_BINARY_DIR}/generated/sph/core/Version.hpp @ONLY)
find_package(ZLIB REQUIRED) # crc32 of checkpoint blocks (VTK links zlib too)
file(GLOB_RECURSE SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(libsph SHARED ${SPH_SOURCES})
# The layers only look down (scripts/check_layers.py): a forbidden include fails the build before libsph compiles.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_custom_target(layerCheck ALL COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check_layers.py
                  ${CMAKE_CURRENT_SOURCE_DIR} COMMENT "libsph: checking that the layers only look down" VERBATIM)
add_dependencies(libsph layerCheck)
set_target_properties(libsph PROPERTIES OUTPUT_NAME sph EXPORT_NAME libsph)
target_include_directories(libsph PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# MPI is public: sph/parallel/Communicator.hpp names MPI_Comm.
target_link_libraries(libsph PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX MPI::MPI_CXX
  PRIVATE nanoflann::nanoflann yaml-cpp PkgConfig::MUPARSER ZLIB::ZLIB ${VTK_LIBRARIES} ${CMAKE_DL_LIBS}
  ${HYPRE_LIBRARY} ${ZOLTAN_LIBRARY})
target_include_directories(libsph SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR} ${ZOLTAN_INCLUDE_DIR})
target_compile_options(libsph PRIVATE -Wall -Wextra)
# The public headers need C++20: a usage requirement, so it reaches out-of-tree consumers of sph::libsph.
target_compile_features(libsph PUBLIC cxx_std_20)
install(TARGETS libsph EXPORT libsphTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_BINARY_DIR}/generated/sph/core/Version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sph/core)
