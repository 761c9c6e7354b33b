"""The demo and benchmark scenes, shipped in the package as pyrender_app.assets (claims/scenes.py reads them)."""
