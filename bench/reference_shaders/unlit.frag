#version 330 core
// Hand-written reference: the unlit model's colour (docs/format.md, "unlit"): the base colour,
// no light. Inputs as customlit's probe lays them out (render/probe.py).
uniform sampler2D probePort0;  // BaseColor, Alpha
out vec4 outValue;

void main()
{
    outValue = vec4(texelFetch(probePort0, ivec2(gl_FragCoord.xy), 0).rgb, 1.0);
}
