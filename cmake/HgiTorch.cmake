# Optional libtorch (Debian: libtorch-dev 1.13) for the int8 SuperPoint backend
# (src/hgi/feature/superpoint_torch.cc). Without it the project builds and runs on OpenCV dnn;
# the backend then reports at run time that it is unavailable.
option(HGI_WITH_TORCH "Build the libtorch SuperPoint backend when libtorch is found" ON)

function(hgi_enable_torch target torch_source)
  if(NOT HGI_WITH_TORCH)
    message(STATUS "libtorch SuperPoint backend: off (HGI_WITH_TORCH=OFF)")
    return()
  endif()
  find_package(Torch QUIET)
  if(NOT Torch_FOUND)
    message(STATUS "libtorch SuperPoint backend: off (libtorch not found; apt-get install libtorch-dev)")
    return()
  endif()
  message(STATUS "libtorch SuperPoint backend: on (Torch ${Torch_VERSION})")
  # Only the backend's source sees the torch headers (as system headers: their warnings are
  # not ours) and the switch. The libraries are linked by file, not through the imported
  # `torch` target, whose usage requirements would change the flags of the whole library.
  set(torch_flags ${TORCH_CXX_FLAGS})
  separate_arguments(torch_flags)
  foreach(dir ${TORCH_INCLUDE_DIRS})
    if(NOT dir STREQUAL "/usr/include")  # already searched; -isystem on it breaks include_next
      list(APPEND torch_flags -isystem ${dir})
    endif()
  endforeach()
  set_source_files_properties(${torch_source} TARGET_DIRECTORY ${target} PROPERTIES
                              COMPILE_DEFINITIONS HGI_WITH_TORCH=1 COMPILE_OPTIONS "${torch_flags}")
  get_filename_component(torch_lib_dir ${TORCH_LIBRARY} DIRECTORY)
  find_library(HGI_TORCH_CPU_LIBRARY torch_cpu PATHS ${torch_lib_dir} NO_DEFAULT_PATH)
  find_library(HGI_C10_LIBRARY c10 PATHS ${torch_lib_dir} NO_DEFAULT_PATH)
  target_link_libraries(${target} PRIVATE ${TORCH_LIBRARY} ${HGI_TORCH_CPU_LIBRARY}
                                          ${HGI_C10_LIBRARY})
endfunction()
