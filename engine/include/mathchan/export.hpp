#pragma once

#if defined(MATHCHAN_BUILDING_ENGINE)
#define MATHCHAN_API __attribute__((visibility("default")))
#else
#define MATHCHAN_API
#endif
