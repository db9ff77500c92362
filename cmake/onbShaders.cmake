# onbShaders.cmake — onb_add_shaders(): GLSL or HLSL -> SPIR-V with
# glslangValidator, with onb.glsl / onb.hlsl on the include path, validated
# with spirv-val.
#
# The one implementation, used by onb's own build (CMakeLists.txt), by the
# installed package (onbConfig.cmake) and by add_subdirectory()/FetchContent.
# Whoever includes this file sets ONB_GLSL_DIR (the folder holding onb.glsl)
# first, and ONB_HLSL_DIR (the folder holding onb.hlsl; default ONB_GLSL_DIR).
#
#   onb_add_shaders(<target> SOURCES <file>...
#                   [OUTPUT_DIR <dir>]        # default: ${CMAKE_CURRENT_BINARY_DIR}/spirv
#                   [TARGET_ENV <env>]        # default: vulkan1.2 for GLSL, vulkan1.1 for HLSL
#                                             # (glslangValidator/spirv-val --target-env)
#                   [INCLUDE_DIRS <dir>...]   # searched after the shader's own folder, before onb's
#                   [STAGE <stage>]           # vert, tesc, tese, geom, frag, comp, ...: for every source
#                   [ENTRY <name>])           # HLSL entry point; default main
#
# A GLSL <file> takes its stage from its extension (.comp, .vert, .frag,
# .rchit, ...). A .hlsl file takes it from STAGE or else from a compound
# suffix (shade.frag.hlsl, blur.comp.hlsl); its entry point is ENTRY or main.
# HLSL defaults to vulkan1.1 because glslang 12 decorates HLSL storage buffers
# (RWStructuredBuffer, ...) BufferBlock, which SPIR-V 1.4 and later (vulkan1.2
# and later) do not allow; no glslang 12 flag changes that. Such a module runs
# on Vulkan 1.1 and newer devices alike.
# Each <file> becomes <OUTPUT_DIR>/<file name>.spv, e.g. shade.comp ->
# shade.comp.spv, shade.frag.hlsl -> shade.frag.hlsl.spv.
# <target> is made to depend on them; their full paths are appended to the
# target property ONB_SPIRV_FILES:
#   get_target_property(spv my_renderer ONB_SPIRV_FILES)
# Edits to any included file rebuild the shader (glslangValidator --depfile).
#
# The same file, run as a script (cmake -P), is the build step itself: it
# compiles, validates and deletes the .spv again when validation fails, so a
# failed validation is not mistaken for an up-to-date output on the next build.

if(CMAKE_SCRIPT_MODE_FILE STREQUAL CMAKE_CURRENT_LIST_FILE)
  # Build step. -DONB_GLSLANG_VALIDATOR -DONB_SPIRV_VAL -DONB_TARGET_ENV
  # -DONB_INCLUDE_DIRS (list) -DONB_SOURCE -DONB_OUTPUT [-DONB_STAGE]
  # [-DONB_HLSL_ENTRY (HLSL sources only)]
  set(include_flags "")
  foreach(dir IN LISTS ONB_INCLUDE_DIRS)
    list(APPEND include_flags "-I${dir}")
  endforeach()
  set(source_flags "")
  if(ONB_HLSL_ENTRY)
    list(APPEND source_flags -D -e "${ONB_HLSL_ENTRY}")
  endif()
  if(ONB_STAGE)
    list(APPEND source_flags -S "${ONB_STAGE}")
  endif()
  execute_process(
    COMMAND "${ONB_GLSLANG_VALIDATOR}" -V ${source_flags} --target-env "${ONB_TARGET_ENV}" ${include_flags}
            --depfile "${ONB_OUTPUT}.d" "${ONB_SOURCE}" -o "${ONB_OUTPUT}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
  # glslangValidator names every file it compiles; show only what else it says
  # (warnings, errors).
  string(REPLACE "${ONB_SOURCE}\n" "" log "${log}")
  string(STRIP "${log}" log)
  if(log)
    message("${log}")
  endif()
  if(NOT rc EQUAL 0)
    file(REMOVE "${ONB_OUTPUT}")
    message(FATAL_ERROR "glslangValidator failed on ${ONB_SOURCE}")
  endif()
  execute_process(COMMAND "${ONB_SPIRV_VAL}" --target-env "${ONB_TARGET_ENV}" "${ONB_OUTPUT}"
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    file(REMOVE "${ONB_OUTPUT}")
    set(hint "")
    if(ONB_HLSL_ENTRY)
      set(hint " (an HLSL storage buffer needs TARGET_ENV vulkan1.1 with glslang 12: it is decorated BufferBlock)")
    endif()
    message(FATAL_ERROR "spirv-val rejected ${ONB_OUTPUT} (from ${ONB_SOURCE})${hint}")
  endif()
  return()
endif()

# DEPFILE for Makefile generators and relative depfile paths (CMP0116) need
# 3.20. include() scopes this policy setting to this file; the function below
# records it and keeps it whatever its caller's policies are.
if(CMAKE_VERSION VERSION_LESS 3.20)
  message(FATAL_ERROR "onb_add_shaders needs CMake 3.20 or newer (this is ${CMAKE_VERSION})")
endif()
cmake_policy(VERSION 3.20...3.25)

if(NOT ONB_GLSL_DIR OR NOT EXISTS "${ONB_GLSL_DIR}/onb.glsl")
  message(FATAL_ERROR "onbShaders.cmake: set ONB_GLSL_DIR to the folder holding onb.glsl before including it "
                      "(it is '${ONB_GLSL_DIR}')")
endif()
if(NOT ONB_HLSL_DIR)
  set(ONB_HLSL_DIR "${ONB_GLSL_DIR}")
endif()
if(NOT EXISTS "${ONB_HLSL_DIR}/onb.hlsl")
  message(FATAL_ERROR "onbShaders.cmake: ONB_HLSL_DIR '${ONB_HLSL_DIR}' has no onb.hlsl")
endif()
# Global properties, not variables: onb_add_shaders may be called from a
# scope that never saw ONB_GLSL_DIR (a parent of add_subdirectory(onb)).
set_property(GLOBAL PROPERTY ONB_GLSL_DIR "${ONB_GLSL_DIR}")
set_property(GLOBAL PROPERTY ONB_HLSL_DIR "${ONB_HLSL_DIR}")
set_property(GLOBAL PROPERTY ONB_SHADERS_SCRIPT "${CMAKE_CURRENT_LIST_FILE}")

# Not REQUIRED here: a project that only uses the C++ headers needs neither.
# Set these cache variables to use other binaries (a Vulkan SDK's, say).
find_program(ONB_GLSLANG_VALIDATOR glslangValidator HINTS "$ENV{VULKAN_SDK}/bin"
             DOC "glslangValidator used by onb_add_shaders")
find_program(ONB_SPIRV_VAL spirv-val HINTS "$ENV{VULKAN_SDK}/bin" DOC "spirv-val used by onb_add_shaders")

# The language of source file `name`, and the stage to give glslang (-S):
# `stage_option` if set; for .hlsl, else the compound suffix (shade.frag.hlsl);
# for GLSL, else none (glslang reads the extension).
function(_onb_shader_language name stage_option out_stage out_hlsl)
  set(stage "${stage_option}")
  set(hlsl FALSE)
  if(name MATCHES "\\.hlsl$")
    set(hlsl TRUE)
    if(NOT stage)
      if(name MATCHES "\\.([a-z0-9]+)\\.hlsl$" AND CMAKE_MATCH_1 MATCHES
         "^(vert|tesc|tese|geom|frag|comp|rgen|rint|rahit|rchit|rmiss|rcall|mesh|task)$")
        set(stage "${CMAKE_MATCH_1}")
      else()
        message(FATAL_ERROR "onb_add_shaders: no stage for ${name}: give STAGE (vert, frag, comp, ...) "
                            "or name it with a compound suffix (${name} -> name.frag.hlsl)")
      endif()
    endif()
  endif()
  set(${out_stage} "${stage}" PARENT_SCOPE)
  set(${out_hlsl} ${hlsl} PARENT_SCOPE)
endfunction()

function(onb_add_shaders target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "OUTPUT_DIR;TARGET_ENV;STAGE;ENTRY" "SOURCES;INCLUDE_DIRS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "onb_add_shaders: unexpected arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_SOURCES)
    message(FATAL_ERROR "onb_add_shaders(${target}): no SOURCES")
  endif()
  if(NOT TARGET ${target})
    message(FATAL_ERROR "onb_add_shaders: no target '${target}' (create it first)")
  endif()
  get_target_property(aliased ${target} ALIASED_TARGET)
  if(aliased)
    set(target ${aliased})
  endif()
  get_target_property(imported ${target} IMPORTED)
  if(imported)
    message(FATAL_ERROR "onb_add_shaders: '${target}' is an imported target; give it a target of this build")
  endif()
  foreach(tool ONB_GLSLANG_VALIDATOR ONB_SPIRV_VAL)
    if(NOT ${tool})
      message(FATAL_ERROR "onb_add_shaders: ${tool} not found (install glslang-tools and spirv-tools, "
                          "or set ${tool} to the program)")
    endif()
  endforeach()

  if(NOT arg_OUTPUT_DIR)
    set(arg_OUTPUT_DIR "${CMAKE_CURRENT_BINARY_DIR}/spirv")
  endif()
  cmake_path(ABSOLUTE_PATH arg_OUTPUT_DIR BASE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  if(NOT arg_ENTRY)
    set(arg_ENTRY main)
  endif()
  get_property(glsl_dir GLOBAL PROPERTY ONB_GLSL_DIR)
  get_property(hlsl_dir GLOBAL PROPERTY ONB_HLSL_DIR)
  get_property(script GLOBAL PROPERTY ONB_SHADERS_SCRIPT)
  set(user_dirs "")
  foreach(dir IN LISTS arg_INCLUDE_DIRS)
    cmake_path(ABSOLUTE_PATH dir BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND user_dirs "${dir}")
  endforeach()

  file(MAKE_DIRECTORY "${arg_OUTPUT_DIR}")
  set(outputs "")
  set(names "")
  foreach(src IN LISTS arg_SOURCES)
    cmake_path(ABSOLUTE_PATH src BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
    cmake_path(GET src FILENAME name)
    if(name IN_LIST names)
      message(FATAL_ERROR "onb_add_shaders(${target}): two sources named ${name} would both write ${name}.spv")
    endif()
    list(APPEND names "${name}")
    set(spv "${arg_OUTPUT_DIR}/${name}.spv")
    _onb_shader_language("${name}" "${arg_STAGE}" stage hlsl)
    set(include_dirs ${user_dirs})
    if(hlsl)
      list(APPEND include_dirs "${hlsl_dir}")
      set(env vulkan1.1)
      set(entry "${arg_ENTRY}")
      set(what "HLSL ${stage}, entry ${entry}")
    else()
      list(APPEND include_dirs "${glsl_dir}")
      set(env vulkan1.2)
      set(entry "")
      set(what "GLSL")
    endif()
    if(arg_TARGET_ENV)
      set(env "${arg_TARGET_ENV}")
    endif()
    # One command-line argument holding the whole list.
    list(REMOVE_DUPLICATES include_dirs)
    list(JOIN include_dirs "$<SEMICOLON>" include_dirs_arg)
    add_custom_command(
      OUTPUT "${spv}"
      COMMAND "${CMAKE_COMMAND}"
              "-DONB_GLSLANG_VALIDATOR=${ONB_GLSLANG_VALIDATOR}" "-DONB_SPIRV_VAL=${ONB_SPIRV_VAL}"
              "-DONB_TARGET_ENV=${env}" "-DONB_INCLUDE_DIRS=${include_dirs_arg}"
              "-DONB_STAGE=${stage}" "-DONB_HLSL_ENTRY=${entry}"
              "-DONB_SOURCE=${src}" "-DONB_OUTPUT=${spv}" -P "${script}"
      MAIN_DEPENDENCY "${src}"
      DEPENDS "${script}"
      DEPFILE "${spv}.d"
      COMMENT "onb_add_shaders: ${name} -> ${name}.spv (${what}, glslangValidator ${env}, spirv-val)"
      VERBATIM)
    list(APPEND outputs "${spv}")
  endforeach()

  # A custom target per call, so a target may call this more than once.
  get_target_property(calls ${target} ONB_SHADER_CALLS)
  if(NOT calls)
    set(calls 0)
  endif()
  math(EXPR calls "${calls} + 1")
  set_target_properties(${target} PROPERTIES ONB_SHADER_CALLS ${calls})
  set(shaders_target ${target}_onb_spirv)
  if(calls GREATER 1)
    set(shaders_target ${target}_onb_spirv_${calls})
  endif()
  add_custom_target(${shaders_target} DEPENDS ${outputs})
  add_dependencies(${target} ${shaders_target})
  set_property(TARGET ${target} APPEND PROPERTY ONB_SPIRV_FILES ${outputs})
endfunction()
