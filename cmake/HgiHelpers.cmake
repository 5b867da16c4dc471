# Warnings for our own targets only (third-party headers are included as SYSTEM).
function(hgi_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wno-deprecated-enum-enum-conversion)
endfunction()

function(hgi_apply_sanitizers target)
  if(HGI_SANITIZE)
    target_compile_options(${target} PUBLIC -fsanitize=${HGI_SANITIZE} -fno-omit-frame-pointer)
    target_link_options(${target} PUBLIC -fsanitize=${HGI_SANITIZE})
  endif()
endfunction()
