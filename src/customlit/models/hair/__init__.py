"""The hair model: ``hair.hlsl``, the azimuthal table generator ``table.py`` and the shipped
table ``HairChiang_130x32.png`` it writes."""
