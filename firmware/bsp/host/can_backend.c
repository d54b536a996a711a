/* Backend selection from a spec string (see can_backend.h). */
#include "bsp/host/can_backend.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

CanBackend *can_backend_open(const char *spec, char *err, size_t errlen)
{
    if (spec == NULL) {
        snprintf(err, errlen, "no CAN backend given");
        return NULL;
    }
    const char *colon = strchr(spec, ':');
    if (colon == NULL || colon[1] == '\0') {
        snprintf(err, errlen, "CAN backend '%s': expected slcan:<dev>[@bitrate], "
                 "socketcan:<if> or lcm:<channel>[@url]", spec);
        return NULL;
    }
    size_t klen = (size_t)(colon - spec);
    const char *arg = colon + 1;
    char buf[256];
    if (strlen(arg) >= sizeof(buf)) {
        snprintf(err, errlen, "CAN backend '%s': argument too long", spec);
        return NULL;
    }
    strcpy(buf, arg);
    if (klen == 5 && strncmp(spec, "slcan", 5) == 0) {
        uint32_t bitrate = 500000u;
        char *at = strrchr(buf, '@');
        if (at != NULL) {
            char *end = NULL;
            unsigned long b = strtoul(at + 1, &end, 10);
            if (end == at + 1 || *end != '\0') {
                snprintf(err, errlen, "CAN backend '%s': bad bitrate '%s'", spec, at + 1);
                return NULL;
            }
            bitrate = (uint32_t)b;
            *at = '\0';
        }
        return can_slcan_open(buf, bitrate, err, errlen);
    }
    if (klen == 9 && strncmp(spec, "socketcan", 9) == 0) {
        return can_socketcan_open(buf, err, errlen);
    }
    if (klen == 3 && strncmp(spec, "lcm", 3) == 0) {
        char *at = strchr(buf, '@');
        const char *url = NULL;
        if (at != NULL) {
            *at = '\0';
            url = at + 1;
        }
        return can_lcm_open(buf, url, 0 /* SENDER_ADCS */, err, errlen);
    }
    snprintf(err, errlen, "CAN backend '%.*s' unknown (slcan, socketcan, lcm)", (int)klen, spec);
    return NULL;
}
