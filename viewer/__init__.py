"""tessera's viewer: everything OpenGL (context, GPU buffers, renderer, scenes, CLI)."""
