# The block kernel's wide-vector files (src/dem/contact_block_x86_64_v3.cpp, _v4.cpp) are compiled
# for AVX2 and AVX-512 and run only where the processor has them. If one of them emitted an
# out-of-line copy of an inline function shared with the rest of the library (a helper of a header
# it includes), the linker could keep that copy for every caller, and a processor without those
# instructions would stop on it. So each must define no global or weak code, only its table of
# kernels (data: a sanitized build adds its own data symbols beside it, which are harmless).
# Run: cmake -DOBJECTS="<object files of tumbler_dem>" -DNM=<nm> -P tests/dem/wide_kernel_symbols.cmake
set(checked 0)
foreach(obj ${OBJECTS})
  if(NOT obj MATCHES "contact_block_x86_64_v[0-9]")
    continue()
  endif()
  math(EXPR checked "${checked} + 1")
  execute_process(COMMAND ${NM} -C --defined-only ${obj} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} failed on ${obj}")
  endif()
  string(REPLACE "\n" ";" lines "${out}")
  set(tables 0)
  foreach(l ${lines})
    if(l MATCHES "^[0-9a-f]+ [DR] tumbler::dem::block_kernels_x86_64_v[0-9]$")
      math(EXPR tables "${tables} + 1")
    elseif(l MATCHES "^[0-9a-f]+ [TWi] ")      # global or weak code: what another file could end up calling
      message(SEND_ERROR "${obj} defines code with external linkage: ${l}")
    endif()
  endforeach()
  if(NOT tables EQUAL 1)
    message(SEND_ERROR "${obj}: its table of kernels (block_kernels_x86_64_v*) is not defined")
  endif()
endforeach()
if(checked EQUAL 0)
  message(FATAL_ERROR "no wide-vector kernel objects among OBJECTS: wrong list?")
endif()
message(STATUS "${checked} wide-vector kernel objects define only their tables")
