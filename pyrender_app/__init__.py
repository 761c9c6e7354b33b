"""pyrender_app: the shading methods of Hast, Barrera and Bengtsson (WSCG 2001)
as GLSL programs, rendered headless and measured against float64 references."""

__version__ = "0.1.0"
