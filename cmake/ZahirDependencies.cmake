# Finds what Zahir's headers need, with messages that say which Debian package brings each piece.
# Used by the build and, installed beside zahirConfig.cmake, by consumers of the installed package.
include(CMakeFindDependencyMacro)

macro(_zahir_require name package)
    if(NOT ${name}_FOUND)
        message(FATAL_ERROR "zahir: ${name} not found. On Debian: apt-get install ${package} "
                            "(or run cmake/install-deps.sh)")
    endif()
endmacro()

find_package(Eigen3 3.3 QUIET NO_MODULE)
_zahir_require(Eigen3 libeigen3-dev)
find_package(glm QUIET)
_zahir_require(glm libglm-dev)
find_package(OpenMesh QUIET)
_zahir_require(OpenMesh libopenmesh-dev)
# glTF: Debian builds tinygltf's implementation (with stb_image and nlohmann-json) into libtinygltf.so.
find_package(TinyGLTF QUIET)
_zahir_require(TinyGLTF libtinygltf-dev)

# Debian's OpenMesh 9 package exports OpenMeshCore with a wrong include prefix in some versions;
# the headers are always in the system include path there, so add it only when the target lacks it.
if(TARGET OpenMeshCore)
    get_target_property(_zahir_om_inc OpenMeshCore INTERFACE_INCLUDE_DIRECTORIES)
    foreach(_dir IN LISTS _zahir_om_inc)
        if(NOT EXISTS "${_dir}")
            message(STATUS "zahir: OpenMeshCore names a missing include directory ${_dir}; using the system one")
            set_property(TARGET OpenMeshCore PROPERTY INTERFACE_INCLUDE_DIRECTORIES "")
        endif()
    endforeach()
endif()

# PNG files (stb_image, stb_image_write: compiled in Debian's libstb) and GL through libepoxy, which dlopens
# libEGL/libGL at run time, so the EGL and GL libraries themselves are not link dependencies.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
    pkg_check_modules(zahir_stb QUIET IMPORTED_TARGET GLOBAL stb)
    pkg_check_modules(zahir_epoxy QUIET IMPORTED_TARGET GLOBAL epoxy)
endif()
set(stb_FOUND ${zahir_stb_FOUND})
_zahir_require(stb "libstb-dev pkg-config")
set(epoxy_FOUND ${zahir_epoxy_FOUND})
_zahir_require(epoxy "libepoxy-dev libegl1-mesa-dev libgl1-mesa-dri")
