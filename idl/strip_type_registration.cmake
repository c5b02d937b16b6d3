# fastddsgen 2.3 (-typeobject) makes every generated struct's constructor call
# register<idl>Types(), which writes to Fast DDS's TypeObjectFactory, a singleton that is not
# safe against concurrent use: messages built on DDS listener threads then race with the main
# thread (and with the factory's destruction at exit). v2vlp::participants registers the types
# once instead (register_types(), before any participant exists), so the calls are removed here.
file(READ "${FILE}" text)
string(REPLACE "    // Just to register all known types\n    registerv2vlp_typesTypes();\n" "" text "${text}")
string(FIND "${text}" "registerv2vlp_typesTypes();" left)
if(NOT left EQUAL -1)
  message(FATAL_ERROR "strip_type_registration: unexpected fastddsgen output in ${FILE}")
endif()
file(WRITE "${FILE}" "${text}")
