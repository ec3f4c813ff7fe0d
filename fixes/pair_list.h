// The project's pair styles: one line per style, as fix_list.h for fixes.
#include "pair_gran_disc2d.h"
