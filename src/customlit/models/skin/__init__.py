"""The skin model: ``skin.hlsl``, the pre-integration LUT generator ``lut.py`` (built per
size, nothing shipped) and the ``customlit lut skin`` arguments ``lut_args.py``."""
