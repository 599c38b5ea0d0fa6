# Shared build settings for every auvgrav target.

# Warnings on, and clean (AUVGRAV_WERROR). Applied to our own targets only.
function(auvgrav_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  if(AUVGRAV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(AUVGRAV_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's -Wmaybe-uninitialized reports false positives inside libstdc++ (<regex>, std::function)
    # when instrumented with ASan at -O2; the Release build keeps the warning.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()

if(AUVGRAV_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "AUVGRAV_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "(tools/fuzz.sh and tools/test.sh --sanitize do), not ${CMAKE_CXX_COMPILER_ID}")
endif()
if(AUVGRAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# auvgrav_add_module(NAME SOURCES ... DEPS ...): library auvgrav_<NAME>, alias auvgrav::<NAME>,
# public headers in <NAME>/include.
function(auvgrav_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target auvgrav_${name})
  if(M_SOURCES)
    add_library(${target} STATIC ${M_SOURCES})
    target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
    target_link_libraries(${target} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
    auvgrav_warnings(${target})
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
    target_link_libraries(${target} INTERFACE ${M_PUBLIC_DEPS})
  endif()
  add_library(auvgrav::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})  # installed as auvgrav::${name} too
  install(TARGETS ${target} EXPORT auvgravTargets ARCHIVE DESTINATION lib)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)  # (io/ keeps its headers in rooms: io/CMakeLists.txt)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION include)
  endif()
endfunction()

# auvgrav_add_test(NAME SOURCES ... LIBS ... LABELS ...): a GoogleTest executable registered with ctest.
# Tests find the shared reference data through AUVGRAV_REFERENCE_DIR and the CLI through AUVGRAV_BIN.
function(auvgrav_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    AUVGRAV_REFERENCE_DIR="${AUVGRAV_REFERENCE_DIR}"
    AUVGRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  auvgrav_warnings(${name})
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT})
endfunction()

# auvgrav_sanitizer_test_environment(): with AUVGRAV_SANITIZE, gives every ctest test of the calling
# directory the sanitizer options of tools/sanitizers/README.md: leak checking on, UBSan stack traces, the
# LSan suppression file there. Tests labelled `dds` also get AUVGRAV_DDS_ASAN_OPTIONS, the one exception
# for Debian's Fast DDS 2.9 (the README there says why it is an option and not a frame suppression). Call
# it at the end of every CMakeLists.txt that registers tests (CMake 3.25 sets test properties per directory).
set(AUVGRAV_DDS_ASAN_OPTIONS "new_delete_type_mismatch=0" CACHE STRING
    "ASan options added for tests labelled dds only (Debian Fast DDS 2.9; tools/sanitizers/README.md)")
# Tests' wall-clock bounds on waiting (e.g. live's --idle-exit-s) are this many times longer under the
# sanitizers (tests/support/time_scale.hpp); assertions on results are not scaled.
set(AUVGRAV_SANITIZE_TIME_SCALE 4 CACHE STRING "AUVGRAV_TEST_TIME_SCALE of the tests in a sanitizer build")
function(auvgrav_sanitizer_test_environment)
  if(NOT AUVGRAV_SANITIZE)
    return()
  endif()
  set(supp ${PROJECT_SOURCE_DIR}/tools/sanitizers)
  set(asan "detect_leaks=1:halt_on_error=1:check_initialization_order=1:strict_init_order=1")
  set(lsan "suppressions=${supp}/lsan.supp:print_suppressions=0")
  set(ubsan "print_stacktrace=1:halt_on_error=1")
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(t ${tests})
    get_test_property(${t} LABELS labels)
    set(a ${asan})
    if("dds" IN_LIST labels AND AUVGRAV_DDS_ASAN_OPTIONS)
      set(a "${a}:${AUVGRAV_DDS_ASAN_OPTIONS}")
    endif()
    set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=${a}" "LSAN_OPTIONS=${lsan}" "UBSAN_OPTIONS=${ubsan}"
                 "AUVGRAV_TEST_TIME_SCALE=${AUVGRAV_SANITIZE_TIME_SCALE}")
  endforeach()
endfunction()
