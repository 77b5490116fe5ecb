// fluidbed version; CMake parses the three numbers below, so keep their form.
#pragma once

#define FLUIDBED_VERSION_MAJOR 0
#define FLUIDBED_VERSION_MINOR 1
#define FLUIDBED_VERSION_PATCH 0
