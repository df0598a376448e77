"""The unlit model: ``unlit.hlsl`` defines the forward fragment itself (no light loop)."""
