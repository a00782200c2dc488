# mobrender — offline path tracer for Minecraft Bedrock entities.
# One static library per module; the link graph enforces DESIGN.md's one-way
# dependencies: core <- molang <- scene <- anim <- raytrace <- mobrender, img beside them.
# Each library exposes only its own folder as include directory, so a module
# cannot even name a header of a module above it.
cmake_minimum_required(VERSION 3.20)
project(mobrender VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every module also goes into libmobrender.so: position-independent code, without semantic
# interposition so calls inside the library still inline as in an executable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
include(GNUInstallDirs)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MR_WERROR "Treat warnings as errors (on in CI)" OFF)
option(MR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(MR_SANITIZE OR MR_FUZZ) # LeakSanitizer and a dlopen'ed C++ module do not mix (see below)
  set(MR_IMG_LAZY_DEFAULT OFF)
else()
  set(MR_IMG_LAZY_DEFAULT ON)
endif()
option(MR_IMG_LAZY "Load OpenImageIO on first use (dlopen) instead of at start-up" ${MR_IMG_LAZY_DEFAULT})

set(MR_WARN -Wall -Wextra -Wshadow)
if(MR_WERROR)
  list(APPEND MR_WARN -Werror)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
add_compile_definitions(_POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
# images say "Software: mobrender <this version>" (src/raytrace/raytrace.h)
add_compile_definitions(MR_RT_VERSION="${PROJECT_VERSION}")
if(MR_SANITIZE)
  # float-cast-overflow is not part of -fsanitize=undefined in gcc or clang; the fuzzers (clang)
  # found (int64_t)1e60 with it, so the suite checks it too. gcc keeps the one compiler for
  # every build (clang would be a second toolchain for the same checks).
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(CGLM REQUIRED IMPORTED_TARGET cglm)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# OpenImageIO's CMake config references a missing path on Debian 12: use pkg-config.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# FFmpeg (Debian's libav* 5.1) for the encoders of src/img (img_encode_av.c) only.
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavfilter libswscale libavutil)
# OpenColorIO: the view transforms of PNG outputs (src/img/img_view.cpp only, next to OIIO).
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO)
find_package(embree 3 REQUIRED)
find_package(Threads REQUIRED)

# mr_add_module(NAME DIR DEPS...) — a static library of every source in DIR.
function(mr_add_module name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.c ${dir}/*.cpp)
  if(MR_IMG_LAZY)
    list(FILTER srcs EXCLUDE REGEX "/img_(oiio|view)\\.cpp$|/img_encode_av\\.c$")   # the OIIO module, built below
  endif()
  if(NOT srcs) # a module still being written: headers only
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${dir})
    target_link_libraries(${name} INTERFACE ${ARGN})
    return()
  endif()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${dir})
  target_compile_options(${name} PRIVATE ${MR_WARN})
  target_link_libraries(${name} PUBLIC ${ARGN})
endfunction()

mr_add_module(mr_core     ${CMAKE_SOURCE_DIR}/src/core Threads::Threads)
mr_add_module(mr_molang   ${CMAKE_SOURCE_DIR}/src/molang   mr_core m)
mr_add_module(mr_scene    ${CMAKE_SOURCE_DIR}/src/scene    mr_molang PkgConfig::CJSON PkgConfig::STB PkgConfig::CGLM)
mr_add_module(mr_anim     ${CMAKE_SOURCE_DIR}/src/anim     mr_scene PkgConfig::CGLM)
# img: image files, sequences and comparison. OpenImageIO (~260 shared libraries) sits behind
# dlopen (src/img/img_load.c) and is loaded on the first img_* call, so commands that never touch
# an image start instantly. The module is written next to the mobrender binary, where img_load.c
# looks first; tests use the baked-in path. Sanitizer builds link it directly instead:
# LeakSanitizer's exit-time scan crashes walking the dynamic TLS of a dlopen'ed C++ module
# ("DTLS … LeakSanitizer has encountered a fatal error").
if(MR_IMG_LAZY)
  mr_add_module(mr_img ${CMAKE_SOURCE_DIR}/src/img mr_core m Threads::Threads ${CMAKE_DL_LIBS})
  # the encoders (FFmpeg, ~170 more shared libraries) and the view transforms (OpenColorIO) live in
  # the same lazily loaded module
  add_library(mobrender_oiio MODULE ${CMAKE_SOURCE_DIR}/src/img/img_oiio.cpp
              ${CMAKE_SOURCE_DIR}/src/img/img_encode_av.c ${CMAKE_SOURCE_DIR}/src/img/img_encode.c
              ${CMAKE_SOURCE_DIR}/src/img/img_view.cpp ${CMAKE_SOURCE_DIR}/src/img/img_view_names.c)
  set_target_properties(mobrender_oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden C_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  target_include_directories(mobrender_oiio PRIVATE ${CMAKE_SOURCE_DIR}/src/img)
  target_compile_definitions(mobrender_oiio PRIVATE MR_IMG_MODULE)
  target_compile_options(mobrender_oiio PRIVATE ${MR_WARN})
  target_link_libraries(mobrender_oiio PRIVATE PkgConfig::OIIO PkgConfig::LIBAV PkgConfig::OCIO)
  target_compile_definitions(mr_img PRIVATE MR_IMG_LAZY
                             MR_IMG_MODULE_PATH="$<TARGET_FILE:mobrender_oiio>")
  add_dependencies(mr_img mobrender_oiio)
else()
  mr_add_module(mr_img ${CMAKE_SOURCE_DIR}/src/img mr_core m PkgConfig::OIIO PkgConfig::LIBAV PkgConfig::OCIO Threads::Threads)
endif()
mr_add_module(mr_frame    ${CMAKE_SOURCE_DIR}/src/frame    mr_anim Threads::Threads)
mr_add_module(mr_raytrace ${CMAKE_SOURCE_DIR}/src/raytrace mr_frame mr_img embree Threads::Threads)
# The render kernels a second time for x86-64-v3 (AVX2, FMA, BMI2), chosen at run time by the CPU
# (src/raytrace/isa/rt_v3.h, rt_isa.c): 5–8 % faster, the same bytes. No contraction of a
# multiply and an add into an FMA in either copy (gcc's ISO C default; clang's is to fuse).
# -fno-math-errno (sqrtf is one instruction, not a branch to libm for errno) and
# -fno-trapping-math (floating-point exceptions are never read: a select may compute both of its
# sides) change no value; they let the loops over a packet's lanes (paths_packet,
# rt_camera_rays) vectorize.
target_compile_options(mr_raytrace PRIVATE -ffp-contract=off -fno-math-errno -fno-trapping-math)
option(MR_RT_V3 "Also build the render kernels for x86-64-v3, chosen at run time" ON)
include(CheckCCompilerFlag)
if(MR_RT_V3 AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  check_c_compiler_flag(-march=x86-64-v3 MR_CC_HAS_X86_64_V3)
  if(MR_CC_HAS_X86_64_V3)
    file(GLOB MR_RT_V3_SRCS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/raytrace/isa/*.c)
    target_sources(mr_raytrace PRIVATE ${MR_RT_V3_SRCS})
    set_source_files_properties(${MR_RT_V3_SRCS} PROPERTIES COMPILE_OPTIONS "-march=x86-64-v3")
    target_compile_definitions(mr_raytrace PRIVATE MR_RT_HAVE_V3)
  endif()
endif()

# job: the library behind every command (include/mobrender.h, the public C API).
mr_add_module(mr_job ${CMAKE_SOURCE_DIR}/src/job mr_raytrace mr_frame mr_img)
target_include_directories(mr_job PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(mr_job PRIVATE MR_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}/scenes" MR_BUILD_DIR="${CMAKE_BINARY_DIR}")

# The command line: a thin client of mr_job. `diff` compiles against img and core only (no
# raytrace or Embree header is visible to it), so image comparison never depends on the renderer.
file(GLOB MR_CLI_SRCS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.c)
list(FILTER MR_CLI_SRCS EXCLUDE REGEX "/cmd_diff\\.c$")
add_library(mr_cli_diff OBJECT ${CMAKE_SOURCE_DIR}/src/cli/cmd_diff.c)
target_include_directories(mr_cli_diff PRIVATE ${CMAKE_SOURCE_DIR}/src/cli ${CMAKE_SOURCE_DIR}/src/img
                           ${CMAKE_SOURCE_DIR}/src/core)
target_compile_options(mr_cli_diff PRIVATE ${MR_WARN})
add_executable(mobrender ${MR_CLI_SRCS} $<TARGET_OBJECTS:mr_cli_diff>)
target_compile_options(mobrender PRIVATE ${MR_WARN})
target_compile_definitions(mobrender PRIVATE MR_VERSION="${PROJECT_VERSION}")
target_link_libraries(mobrender PRIVATE mr_job)
set_target_properties(mobrender PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# ---- the installable library: libmobrender.a / libmobrender.so + include/mobrender.h ----
# The same objects as the command, except image I/O: the library links OpenImageIO directly
# (a program that links libmobrender has no mobrender binary beside it to find a module by).
file(GLOB MR_IMG_SRCS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/img/*.c ${CMAKE_SOURCE_DIR}/src/img/*.cpp)
add_library(mr_img_direct OBJECT ${MR_IMG_SRCS})
target_include_directories(mr_img_direct PRIVATE ${CMAKE_SOURCE_DIR}/src/img ${CMAKE_SOURCE_DIR}/src/core)
target_compile_options(mr_img_direct PRIVATE ${MR_WARN})
target_link_libraries(mr_img_direct PRIVATE PkgConfig::OIIO PkgConfig::LIBAV PkgConfig::OCIO)
set(MR_LIB_MODULES mr_core mr_molang mr_scene mr_anim mr_frame mr_raytrace mr_job)
set(MR_LIB_OBJECTS $<TARGET_OBJECTS:mr_img_direct>)
foreach(m ${MR_LIB_MODULES})
  list(APPEND MR_LIB_OBJECTS $<TARGET_OBJECTS:${m}>)
endforeach()
set(MR_LIB_DEPS embree PkgConfig::CJSON PkgConfig::STB PkgConfig::OIIO PkgConfig::LIBAV PkgConfig::OCIO Threads::Threads m)
add_library(mobrender_shared SHARED ${MR_LIB_OBJECTS})
add_library(mobrender_static STATIC ${MR_LIB_OBJECTS})
foreach(t mobrender_shared mobrender_static)
  set_target_properties(${t} PROPERTIES OUTPUT_NAME mobrender LINKER_LANGUAGE CXX
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
  target_link_libraries(${t} PRIVATE ${MR_LIB_DEPS})
endforeach()
set_target_properties(mobrender_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
file(RELATIVE_PATH MR_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p") # relocatable: found from the .pc
configure_file(${CMAKE_SOURCE_DIR}/mobrender.pc.in ${CMAKE_BINARY_DIR}/mobrender.pc @ONLY)

# cmake --install build --prefix P: bin/mobrender, lib/libmobrender.{a,so}, lib/mobrender/ (the
# OpenImageIO module the command loads on first use), include/mobrender.h, lib/pkgconfig/
# mobrender.pc, and share/mobrender/ (the data folder: default scene, its pack, game profile).
install(TARGETS mobrender RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS mobrender_shared mobrender_static LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(MR_IMG_LAZY)
  install(TARGETS mobrender_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/mobrender)
endif()
install(FILES ${CMAKE_SOURCE_DIR}/include/mobrender.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_BINARY_DIR}/mobrender.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(FILES ${CMAKE_SOURCE_DIR}/scenes/default.json DESTINATION ${CMAKE_INSTALL_DATADIR}/mobrender)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/scenes/packs/zoo DESTINATION ${CMAKE_INSTALL_DATADIR}/mobrender/packs)
install(FILES ${CMAKE_SOURCE_DIR}/scenes/game-profile.json DESTINATION ${CMAKE_INSTALL_DATADIR}/mobrender OPTIONAL)
# the default equipment of fresh mobs (issue 14, docs/scene-format.md "Default equipment")
install(FILES ${CMAKE_SOURCE_DIR}/scenes/default-equipment.json DESTINATION ${CMAKE_INSTALL_DATADIR}/mobrender OPTIONAL)

enable_testing()
add_subdirectory(tests)

# Fuzz targets (fuzz/): always built as corpus-replay tests; libFuzzer binaries with -DMR_FUZZ=ON (clang).
if(EXISTS ${CMAKE_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
