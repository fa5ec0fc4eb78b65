// The DEM engine as the fuzz build links it. clang 14 takes the address of
// Engine::forces<Law, Friction> in src/dem/engine.cpp (inside a generic lambda,
// before the template's definition) without instantiating it, so a program
// built with clang that reaches the engine fails to link. The fuzz targets link
// this object ahead of the library: it is engine.cpp itself plus the force
// loops, instantiated explicitly for every contact law, and the linker then
// leaves the library's engine.cpp.o out. A new contact law goes here too (the
// link says which one is missing).
#include "../../src/dem/engine.cpp"

namespace swelldem::dem {
template void Engine::forces<HertzMindlin, true>();
template void Engine::forces<HertzMindlin, false>();
template void Engine::forces<LinearSpring, true>();
template void Engine::forces<LinearSpring, false>();
}  // namespace swelldem::dem
