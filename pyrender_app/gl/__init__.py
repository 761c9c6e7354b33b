"""The GL engine: programs from the registry's records, shader chunks, the renderer and its GL objects, platforms."""
