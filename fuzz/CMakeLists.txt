# Fuzz targets (fuzz/README.md): with SPH_FUZZ=ON and clang, libFuzzer executables fuzzCaseLoader and
# fuzzParticleFile (the whole build then carries -fsanitize=fuzzer-no-link,address,undefined; see the top-level
# CMakeLists.txt). With any compiler, replay executables run the saved inputs of fuzz/regressions/<target>
# once each as ctest entries (label unit), so a fixed crash stays fixed in the default build.
set(sph_fuzz_targets CaseLoader ParticleFile)
foreach(t IN LISTS sph_fuzz_targets)
  if(SPH_FUZZ)
    add_executable(fuzz${t} ${CMAKE_CURRENT_SOURCE_DIR}/Fuzz${t}.cpp)
    target_link_libraries(fuzz${t} PRIVATE libsph)
    target_link_options(fuzz${t} PRIVATE -fsanitize=fuzzer)
  endif()
  if(SPH_BUILD_TESTS)
    string(SUBSTRING ${t} 0 1 first)
    string(TOLOWER ${first} first)
    string(SUBSTRING ${t} 1 -1 rest)
    set(dir ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${first}${rest})
    add_executable(fuzzReplay${t} ${CMAKE_CURRENT_SOURCE_DIR}/Fuzz${t}.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ReplayMain.cpp)
    target_link_libraries(fuzzReplay${t} PRIVATE libsph)
    add_test(NAME fuzzRegressions${t} COMMAND fuzzReplay${t} ${dir})
    set_tests_properties(fuzzRegressions${t} PROPERTIES LABELS unit)
  endif()
endforeach()
