"""The cloth model: ``cloth.hlsl``, the directional-albedo table generator ``dfg.py`` and the
shipped table ``ClothDFG_257x129.png`` it writes."""
