#pragma once
// Image moved to core/image.hpp (core/material.hpp needs it, and core includes no higher layer). This include
// keeps working.
#include "zahir/core/image.hpp"
