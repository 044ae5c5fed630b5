# The ros-jazzy-* PyPI wheels were built in a manylinux container, and their exported
# "<pkg>__rosidl_generator_py" targets name that container's Python headers
# and numpy headers (/opt/python/cp311-cp311/include/python3.11 and
# /opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include) in
# INTERFACE_INCLUDE_DIRECTORIES.  CMake's
# generate step rejects a non-existent include directory of an imported target, so the
# build would fail (or, if the error were ignored, compile against headers that are not there).
# The right headers are those of the interpreter we generate for: replace each stale entry by
# Python3_INCLUDE_DIRS or Python3_NumPy_INCLUDE_DIRS on every imported target that carries it.
# Any other stale /opt/python path is a new wheel defect and stops the build with its name.
function(repair_wheel_python_includes)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  get_property(imported_targets DIRECTORY PROPERTY IMPORTED_TARGETS)
  foreach(target IN LISTS imported_targets)
    get_target_property(include_dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
    if(NOT include_dirs)
      continue()
    endif()
    set(repaired "")
    set(changed FALSE)
    foreach(dir IN LISTS include_dirs)
      if(NOT dir MATCHES "^/opt/python/cp[0-9]+-cp[0-9]+/" OR EXISTS "${dir}")
        list(APPEND repaired "${dir}")
      elseif(dir MATCHES "/include/python[0-9.]+$")
        list(APPEND repaired ${Python3_INCLUDE_DIRS})
        set(changed TRUE)
      elseif(dir MATCHES "/numpy/(_core|core)/include$")
        list(APPEND repaired ${Python3_NumPy_INCLUDE_DIRS})
        set(changed TRUE)
      else()
        message(FATAL_ERROR "imported target ${target} names the non-existent wheel-builder path "
          "'${dir}', which repair_wheel_python_includes does not know how to map; "
          "add a rule for it in ${CMAKE_CURRENT_FUNCTION_LIST_FILE}")
      endif()
    endforeach()
    if(changed)
      list(REMOVE_DUPLICATES repaired)
      set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${repaired}")
      message(STATUS "repaired wheel Python include directory of ${target}")
    endif()
  endforeach()
endfunction()
