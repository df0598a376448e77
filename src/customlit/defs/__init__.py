"""The catalog, as data: what nodes, lighting models, feature keywords, URP profiles and custom
model functions exist, with their ports and options. Everything here is plain records that the
loader, the IR builder, the targets and the CLI read; nothing here generates code, so it sits
below all of them (see ``tests/test_layers.py``)."""
