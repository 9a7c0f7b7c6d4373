/* plot_csv.c - a picture's CSV file (plot_csv.h). */
#include "plot_csv.h"

#include <errno.h>

#include "amb_base.h"

int plot_csv_write(const char *path, plot_csv_fn rows, const void *data)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return AMB_EIO;
    int rc = rows(f, data);
    int bad = ferror(f), e = errno;
    if (fclose(f) != 0)
        bad = 1;
    else
        errno = e;
    if (rc != AMB_OK)
        return rc;
    return bad ? AMB_EIO : AMB_OK;
}
