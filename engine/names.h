/* names: how C code names a uniform, an attribute or a parameter: HL_NAME(u_time).
 * In the editor that is "u_time". The release renames uniforms and attributes in its
 * minified shaders and gives parameters short names: there (HL_PLAYER with
 * HL_FROZEN_NAMES) HL_NAME(u_time) is the short name from the export's frozen_names.h, so the
 * C side and the shaders agree and the long names are not in the executable.
 * Names handed to GL go through hl_name: the identity in the release; in the editor a
 * map the export sets while it renders with the renamed shaders, to check them. */
#ifndef HL_NAMES_H
#define HL_NAMES_H

#if defined(HL_PLAYER) && defined(HL_FROZEN_NAMES)
#include "frozen_names.h" /* build/release/frozen_names.h: #define HLN_u_time "a" ... */
#define HL_NAME(x) HLN_##x
#else
#define HL_NAME(x) #x
#endif

#ifdef HL_PLAYER
#define hl_name(name) (name)
#else
/* name through the map (itself when the map has no entry or none is set) */
const char *hl_name(const char *name);
/* sets the map, NULL to clear it */
void hl_name_map(const char *(*map)(void *user, const char *name), void *user);
#endif

#endif
