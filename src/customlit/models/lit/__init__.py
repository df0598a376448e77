"""The lit model (URP's metallic GGX workflow, as URP Lit computes it): ``lit.hlsl``."""
