/* guard_mask.c — a family with one guard disarmed (guard_mask.h): make()
 * calls the user's make into the storage behind a small header and
 * returns forwarders whose params is the header. */
#include "guard_mask.h"

#include <stddef.h>
#include <stdio.h>

static size_t header_size(void)
{
    size_t a = _Alignof(max_align_t);
    return (sizeof(sd_guard_masked) + a - 1) / a * a;
}

static int m_rhs(double t, const double *y, double *f, void *p)
{
    const sd_guard_masked *m = p;
    return m->sys.rhs(t, y, f, m->sys.params);
}

static void m_guards(double t, const double *y, double *g, int *dir, void *p)
{
    const sd_guard_masked *m = p;
    m->sys.guards(t, y, g, dir, m->sys.params);
    dir[m->guard] = 0;
}

static double m_next(double t, void *p)
{
    const sd_guard_masked *m = p;
    return m->sys.next_time_event(t, m->sys.params);
}

static int m_handle(double t, double *y, int which, void *p)
{
    const sd_guard_masked *m = p;
    return m->sys.handle_event(t, y, which, m->sys.params);
}

static int m_sync(double t, double *y, void *p)
{
    const sd_guard_masked *m = p;
    return m->sys.sync(t, y, m->sys.params);
}

static int m_jac(double t, const double *y, double *J, void *p)
{
    const sd_guard_masked *m = p;
    return m->tan.jacobian(t, y, J, m->sys.params);
}

static void m_reset_jac(double *R, void *p)
{
    const sd_guard_masked *m = p;
    m->tan.reset_jacobian(R, m->sys.params);
}

static void m_guard_grad(double t, const double *y, size_t i, double *grad, double *dgdt, void *p)
{
    const sd_guard_masked *m = p;
    m->tan.guard_gradient(t, y, i, grad, dgdt, m->sys.params);
}

static int m_param_jac(double t, const double *y, double *Jp, void *p)
{
    const sd_guard_masked *m = p;
    return m->tan.param_jacobian(t, y, Jp, m->sys.params);
}

static void m_event_jac(double t, const double *y, double *Rz, double *dtau, void *p)
{
    const sd_guard_masked *m = p;
    m->tan.event_jacobian(t, y, Rz, dtau, m->sys.params);
}

static int m_make(void *ctx, const double *param, const double *y0, void *storage, sd_family_instance *in, char *err,
                  size_t errlen)
{
    const sd_guard_mask *c = ctx;
    sd_guard_masked *m = storage;
    sd_family_instance inner = {0};
    int rc = c->inner->make(c->inner->ctx, param, y0, (char *)storage + header_size(), &inner, err, errlen);
    if (rc) return rc;
    if (c->guard >= inner.sys.nguards || !inner.sys.guards) {
        snprintf(err, errlen, "guard %zu to disarm, but the system has %zu guards", c->guard, inner.sys.nguards);
        return 1;
    }
    m->sys = inner.sys;
    m->tan = inner.tan;
    m->guard = c->guard;
    const sd_system *s = &inner.sys;
    in->sys = (sd_system){s->dim, m_rhs, s->nguards, m_guards, s->next_time_event ? m_next : NULL,
                          s->handle_event ? m_handle : NULL, s->sync ? m_sync : NULL, m};
    const sd_tangent_system *t = &inner.tan;
    in->tan = (sd_tangent_system){t->jacobian ? m_jac : NULL, t->reset_jacobian ? m_reset_jac : NULL,
                                  t->guard_gradient ? m_guard_grad : NULL, t->nparam,
                                  t->param_jacobian ? m_param_jac : NULL,
                                  t->event_jacobian ? m_event_jac : NULL};
    in->period = inner.period;
    return 0;
}

static void m_release(void *ctx, void *storage)
{
    const sd_guard_mask *c = ctx;
    if (c->inner->release) c->inner->release(c->inner->ctx, (char *)storage + header_size());
}

void sd_guard_mask_family(const sd_family *f, size_t guard, sd_guard_mask *ctx, sd_family *out)
{
    ctx->inner = f;
    ctx->guard = guard;
    *out = *f;
    out->storage_size = header_size() + f->storage_size;
    out->make = m_make;
    out->release = m_release;
    out->ctx = ctx;
}
