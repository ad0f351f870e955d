/*
 * shaders_material.c - built-in surface material shaders (px-shaders(5) lists them).
 * Every shader follows shader.h's modification rule.
 */
#include <math.h>

#include "shader.h"

const px_shader_def px_shaders_material[] = {
	{ NULL, 0, NULL, NULL, NULL }
};
