find_package(GTest REQUIRED)
include(GoogleTest)
# sph_test(<name> LABEL <label> [TIMEOUT <s>] SOURCES <files...>): one GoogleTest executable, every test case a
# ctest entry (TIMEOUT: seconds per case, default ctest's).
function(sph_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES" ${ARGN})
  set(timeout)
  if(T_TIMEOUT)
    set(timeout TIMEOUT ${T_TIMEOUT})
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE libsph sph_static_plugins GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SPH_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # Passive OpenMP waiting: ctest -j2 runs two test processes on two cores, and spinning threads of one would
  # starve the other (measured: a 2-thread ISPH step 4-5x slower under load with the default active wait).
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} ENVIRONMENT "OMP_WAIT_POLICY=passive;OMP_NUM_THREADS=1"
                       ${timeout} DISCOVERY_TIMEOUT 60)
endfunction()
file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
sph_test(unitTests LABEL unit SOURCES ${unit_sources})
# The VTK I/O tests read files back with VTK's own reader; ParametersTest parses YAML.
target_link_libraries(unitTests PRIVATE ${VTK_LIBRARIES} yaml-cpp)

# Integration tests: the real dlopen() plugin loader on the built plugins, plus a test-only plugin with a
# wrong ABI version, kept out of the real plugin directory.
add_library(sphplugin_WrongAbi MODULE ${CMAKE_CURRENT_SOURCE_DIR}/integration/WrongAbiPlugin.cpp)
target_link_libraries(sphplugin_WrongAbi PRIVATE libsph)
set_target_properties(sphplugin_WrongAbi PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test-plugins)
file(GLOB integration_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/*Test.cpp)
sph_test(integrationTests LABEL integration SOURCES ${integration_sources})
get_property(sph_plugin_ids GLOBAL PROPERTY SPH_PLUGINS) # the .so files, also those not linked statically
foreach(id IN LISTS sph_plugin_ids)
  add_dependencies(integrationTests sphplugin_${id})
endforeach()
add_dependencies(integrationTests sphplugin_WrongAbi)

# Convergence claims of every registered Laplacian / Hessian model and the seed's findings (tests/convergence).
sph_test(convergenceTests LABEL convergence SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/convergence/ConvergenceTest.cpp)

# Installed package: cmake --install, build examples/plugin-template against it with find_package(libsph), run
# the installed sphVerify on the out-of-tree plugin (tests/install/test_install.sh).
add_test(NAME installedPluginTemplate
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/install-test)
set_tests_properties(installedPluginTemplate PROPERTIES LABELS integration TIMEOUT 600)

# The layer rules of libsph (tests/layers/test_layers.sh): a forbidden include is refused by the check the build runs.
add_test(NAME layerCheckRefusesForbiddenIncludes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers/test_layers.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-tmp/layers)
set_tests_properties(layerCheckRefusesForbiddenIncludes PROPERTIES LABELS unit TIMEOUT 60)

# sphRun end to end (tests/integration/SphRunTest.cpp): runs the built app on case directories and reads its VTK
# output back with VTK's own reader.
add_dependencies(integrationTests sphRun sphVerify)
target_link_libraries(integrationTests PRIVATE ${VTK_LIBRARIES})

# ISPH regression cases against reference data (tests/regression): Re 100 cavity vs Ghia, Poiseuille, Taylor-Green.
# Tolerances for the cavity (RMS < 0.01 U, max < 0.02 U) are about 1.6x the deviation measured when the case
# was set up (u: RMS 0.0061, max 0.0113; v: RMS 0.0037, max 0.0059 at t = 20), so a regression of the walls
# or of the operators shows, while round-off and thread-count effects do not.
set(sph_re100_tolerance SPH_RE100_RMS=0.01 SPH_RE100_MAX=0.02)
sph_test(regressionTests LABEL regression SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/regression/CaseRegressionTest.cpp)
target_compile_definitions(regressionTests PRIVATE ${sph_re100_tolerance})
add_dependencies(regressionTests sphplugin_NavierSlipWall) # loaded by its boundary-condition test

# kill -9 at random moments (scripts/kill9_check.sh): the newest checkpoint and every .pvd entry stay readable,
# and --restart continues from what a killed run left. A fixed seed, so a failure repeats.
add_test(NAME kill9Check COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/kill9_check.sh $<TARGET_FILE:sphRun> 4 2024
                                 ${CMAKE_BINARY_DIR}/test-tmp/kill9Check)
set_tests_properties(kill9Check PROPERTIES LABELS integration TIMEOUT 300)

# Hard-case suite (tests/stability): cases at the edge of what the solver and the operators handle, each run by the
# built sphRun (or the operator API) and required to stay bounded and finite or to be stopped with a clear one-line
# message. Label `stability` (short, about a minute each), label `stability-long` (tests/stability/long: Re 10 000
# to t = 100 L/U, Re 100 to t = 200 L/U; 408 s in the seventh session). `stability` is in .ci/run (since the sixth
# session), `stability-long` is not.
file(GLOB stability_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stability/*Test.cpp)
sph_test(stabilityTests LABEL stability TIMEOUT 900 SOURCES ${stability_sources})
file(GLOB stability_long_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stability/long/*Test.cpp)
sph_test(stabilityLongTests LABEL stability-long TIMEOUT 21600 SOURCES ${stability_long_sources})
target_compile_definitions(stabilityLongTests PRIVATE ${sph_re100_tolerance})
foreach(t stabilityTests stabilityLongTests)
  target_link_libraries(${t} PRIVATE ${VTK_LIBRARIES})
  add_dependencies(${t} sphRun)
  foreach(id IN LISTS sph_plugin_ids)
    add_dependencies(${t} sphplugin_${id})
  endforeach()
endforeach()

# Decomposed runs (tests/mpi, label mpi): the parts of sph/parallel under mpirun -np 2 (one ctest entry; every rank
# runs every case), and whole cases on 2 ranks against 1 (tests/mpi/test_ranks_agree.sh). CI runs as root, which
# OpenMPI refuses without its two run-as-root variables; --oversubscribe lets ctest -j2 run two of them at once.
find_program(SPH_MPIEXEC NAMES mpirun mpiexec REQUIRED)
set(sph_mpi_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_WAIT_POLICY=passive;OMP_NUM_THREADS=1")
add_executable(mpiTests ${CMAKE_CURRENT_SOURCE_DIR}/mpi/MpiTest.cpp)
target_link_libraries(mpiTests PRIVATE libsph GTest::gtest)
add_test(NAME mpiParts COMMAND ${SPH_MPIEXEC} --oversubscribe -np 2 $<TARGET_FILE:mpiTests>)
set_tests_properties(mpiParts PROPERTIES LABELS mpi TIMEOUT 300 ENVIRONMENT "${sph_mpi_env}")
sph_test(ranksAgreeTests LABEL mpi TIMEOUT 600 SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mpi/RanksAgreeTest.cpp)
target_link_libraries(ranksAgreeTests PRIVATE ${VTK_LIBRARIES})
target_compile_definitions(ranksAgreeTests PRIVATE SPH_MPIEXEC="${SPH_MPIEXEC}")
add_dependencies(ranksAgreeTests sphRun)
