// CustomLit URP compile-check stub (not Unity code). URP Deprecated.hlsl aliases used by old code.
#ifndef UNIVERSAL_DEPRECATED_INCLUDED
#define UNIVERSAL_DEPRECATED_INCLUDED
#define SCREENSPACE_TEXTURE         TEXTURE2D_X
#define SCREENSPACE_TEXTURE_FLOAT   TEXTURE2D_X_FLOAT
#define SCREENSPACE_TEXTURE_HALF    TEXTURE2D_X_HALF
#define kDieletricSpec kDielectricSpec
#define DirectBDRF     DirectBRDF
#endif
