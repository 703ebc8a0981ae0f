# tests/daveml: the DAVE-ML importer (generator/daveml.c) and `aerolin verify` (generator/verify.c).
if(NOT TARGET aerolin_gen)
  return()
endif()
