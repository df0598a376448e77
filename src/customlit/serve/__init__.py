"""``customlit serve``: a live material viewer in the browser (docs/serve.md).

The page draws with WebGL2 from the graph's GLSL ES 3.00 programs; everything it binds (uniform
values, draw order, render state, shadow-map layout, textures) comes from the server, which runs
the moderngl preview's own code to compute it (:mod:`customlit.serve.plan`), so the page and
``customlit preview`` cannot drift apart. The web layer (:mod:`customlit.serve.app`) needs the
``[serve]`` extra: starlette, uvicorn, websockets and watchfiles.
"""
