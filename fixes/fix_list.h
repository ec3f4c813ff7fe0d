// The project's fix styles: one line per style.  Adding a fix is its two
// files in fixes/ plus one line here.
#include "fix_chamber_delete.h"
#include "fix_deck_check.h"
#include "fix_region_friction.h"
#include "fix_slab2d.h"
#include "fix_timestep_guard.h"
#include "fix_tunnel_advance.h"
#include "fix_shear_platen.h"
#include "fix_local_damping.h"
#include "fix_nve_disc2d.h"
#include "fix_far_field_sleep.h"
#include "fix_rank_split.h"
#include "fix_wall_disc2d.h"
