# Third-party packages, all from Debian 12 (scripts/setup.sh installs them; see
# docs/dependencies.md for why each is here). Eigen must come before CGAL when CGAL
# arrives: CGAL prepends a FindEigen3 module that defines no Eigen3::Eigen.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# CGAL is header-only and brings GMP, MPFR, Boost and -frounding-math; only the few .cc files
# that include it link CGAL::CGAL (each costs 20-40 s and 1.5 GB to compile).
# The sanitizer build is Debug on purpose: CGAL's notice about it is not for us.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
# libccd's config calls itself 2.0 although Debian ships 2.1: ask for no version.
find_package(ccd REQUIRED CONFIG)
find_package(fcl 0.7 REQUIRED CONFIG)
find_package(yaml-cpp 0.7 REQUIRED CONFIG)
find_package(nlohmann_json 3.11 REQUIRED CONFIG)
find_package(CLI11 2.1 REQUIRED CONFIG)
# TBB: the verifier's trials in parallel (verify/campaign.cc, private).
find_package(TBB 2021 REQUIRED CONFIG)
# MPI: `mpirun -n P finemotion verify` splits a campaign over ranks (cli/mpi_ranks.cc, the
# only file that sees it; docs/scaling.md). AUTO builds it when Debian's OpenMPI is there,
# ON requires it, OFF leaves it out; FINEMOTION_MPI says what this build has.
set(FINEMOTION_WITH_MPI AUTO CACHE STRING "MPI build of verify: AUTO (when MPI is found), ON, OFF")
set_property(CACHE FINEMOTION_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
string(TOUPPER "${FINEMOTION_WITH_MPI}" _fm_with_mpi)
if(_fm_with_mpi STREQUAL "AUTO")
  find_package(MPI COMPONENTS CXX)
  set(FINEMOTION_MPI ${MPI_CXX_FOUND})
elseif(_fm_with_mpi MATCHES "^(ON|YES|TRUE|Y|1)$")
  find_package(MPI REQUIRED COMPONENTS CXX)
  set(FINEMOTION_MPI ON)
elseif(_fm_with_mpi MATCHES "^(OFF|NO|FALSE|N|0)$")
  set(FINEMOTION_MPI OFF)
else()
  # A typo must not silently mean ON (CMake takes any other string as true).
  message(FATAL_ERROR "FINEMOTION_WITH_MPI=${FINEMOTION_WITH_MPI}: must be AUTO, ON or OFF")
endif()
if(FINEMOTION_MPI)
  message(STATUS "finemotion: MPI build of verify (MPI ${MPI_CXX_VERSION}, ${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "finemotion: no MPI (FINEMOTION_WITH_MPI=${FINEMOTION_WITH_MPI})")
endif()
# MuJoCo: the second physics engine of simulate and verify (--engine mujoco, sim/mujoco_plant.cc,
# the only file that includes it) and the load check of export-mjcf's tests. AUTO builds it
# when Debian's libmujoco-dev is there, ON requires it, OFF leaves it out (export-mjcf still
# writes MJCF: it is text); FINEMOTION_MUJOCO says what this build has.
set(FINEMOTION_WITH_MUJOCO AUTO CACHE STRING "MuJoCo engine: AUTO (when MuJoCo is found), ON, OFF")
set_property(CACHE FINEMOTION_WITH_MUJOCO PROPERTY STRINGS AUTO ON OFF)
string(TOUPPER "${FINEMOTION_WITH_MUJOCO}" _fm_with_mujoco)
if(_fm_with_mujoco STREQUAL "AUTO")
  find_package(mujoco 2.2.2 CONFIG QUIET)
  set(FINEMOTION_MUJOCO ${mujoco_FOUND})
elseif(_fm_with_mujoco MATCHES "^(ON|YES|TRUE|Y|1)$")
  find_package(mujoco 2.2.2 REQUIRED CONFIG)
  set(FINEMOTION_MUJOCO ON)
elseif(_fm_with_mujoco MATCHES "^(OFF|NO|FALSE|N|0)$")
  set(FINEMOTION_MUJOCO OFF)
else()
  message(FATAL_ERROR "FINEMOTION_WITH_MUJOCO=${FINEMOTION_WITH_MUJOCO}: must be AUTO, ON or OFF")
endif()
if(FINEMOTION_MUJOCO)
  # Debian's target lists /usr/include/libqhull_r/, which its package does not install:
  # CMake refuses a target whose include folder does not exist. Keep the folders that do.
  get_target_property(_fm_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(_fm_mujoco_kept)
  foreach(_dir IN LISTS _fm_mujoco_includes)
    if(EXISTS "${_dir}")
      list(APPEND _fm_mujoco_kept "${_dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_fm_mujoco_kept}")
  message(STATUS "finemotion: MuJoCo engine (MuJoCo ${mujoco_VERSION})")
else()
  message(STATUS "finemotion: no MuJoCo engine (FINEMOTION_WITH_MUJOCO=${FINEMOTION_WITH_MUJOCO})")
endif()
# NLopt ships two configs (nlopt and nlopt_cxx); which one a plain find_package meets depends
# on the search order, so pin the C++ one (the planner's robust choice uses its nlopt.hpp).
if(NOT NLopt_DIR)
  set(NLopt_DIR "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx")
endif()
find_package(NLopt 2.7 REQUIRED CONFIG)
# urdfdom: the URDF loader (control/urdf_loader.cc, private); its config gives imported
# targets urdfdom::urdfdom_model (and brings console_bridge and urdfdom_headers).
find_package(urdfdom REQUIRED CONFIG)
# TinyXML 2.6, the XML parser urdfdom 3.0 reads with: the URDF loader walks a file's joint graph
# with it before urdfdom does, so that both see the same elements. No CMake config: pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
# KDL is the independent implementation our robot dynamics are checked and timed against:
# tests and bench only. Its config defines no target, only orocos_kdl_LIBRARIES (a bare
# library name) and include folders: wrap them in an imported target.
if(FINEMOTION_BUILD_TESTS OR FINEMOTION_BUILD_BENCH)
  find_package(orocos_kdl 1.5 REQUIRED CONFIG)
  add_library(finemotion::kdl INTERFACE IMPORTED)
  target_link_libraries(finemotion::kdl INTERFACE ${orocos_kdl_LIBRARIES} Eigen3::Eigen)
  target_include_directories(finemotion::kdl INTERFACE ${orocos_kdl_INCLUDE_DIRS})
endif()
if(FINEMOTION_BUILD_TESTS)
  find_package(GTest 1.12 REQUIRED CONFIG)
  find_package(tinyxml2 REQUIRED CONFIG)
  # Python's jsonschema is the independent validator of the published schemas
  # (tests/tools/validate_json_schema.py). scripts/setup.sh installs Debian's
  # python3-jsonschema, which only Debian's interpreter sees: prefer it to a python3 found
  # earlier in PATH (pyenv, a venv) that may lack the module.
  find_program(FINEMOTION_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  find_program(FINEMOTION_PYTHON3 NAMES python3 REQUIRED)
endif()
if(FINEMOTION_BUILD_BENCH)
  find_package(benchmark 1.7 REQUIRED CONFIG)
endif()
