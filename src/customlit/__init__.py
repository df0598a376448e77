"""customlit: a shader-graph compiler for custom lighting models in Unity URP."""
