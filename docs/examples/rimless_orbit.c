/* A user's own program using pdtk's generated rimless-wheel simulator.
 *
 *   cc -std=c99 -O2 -I generated/rimless_wheel_2d rimless_orbit.c generated/rimless_wheel_2d/rimless_wheel_2d.c -lm
 *
 * Iterates the return map from a fast start until the wheel settles, printing each collision. */
#include <stdio.h>
#include "rimless_wheel_2d.h"

int main(void)
{
    struct rimless_wheel_2d_params p;
    struct rimless_wheel_2d_options opt;
    struct rimless_wheel_2d_event ev;
    double z = 2.0, z_next;
    int k, status;

    rimless_wheel_2d_default_params(&p); /* n = 6, 2J = 0.5 */
    p.slope = 3.141592653589793 / 4;      /* steep: alpha > pi/n */
    rimless_wheel_2d_default_options(&opt);
    if (rimless_wheel_2d_check_params(&p) != 0) {
        fprintf(stderr, "invalid parameters\n");
        return 1;
    }
    for (k = 1; k <= 40; ++k) {
        status = rimless_wheel_2d_section_map(&p, &opt, &z, &z_next, &ev);
        if (status != RIMLESS_WHEEL_2D_OK) {
            fprintf(stderr, "collision %d: %s\n", k, rimless_wheel_2d_status_message(status));
            return 1;
        }
        printf("collision %2d: z = %.12f after %.6f time units\n", k, z_next, ev.t);
        z = z_next;
    }
    return 0;
}
