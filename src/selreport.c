/* SPDX-License-Identifier: MIT */
/* selreport: the hardware trade's table (include/selreport.h). */
#include "selreport.h"

#include <math.h>
#include <string.h>

#include "mdreport.h"
#include "utf8.h"

/* Append WORD to BUF, in single quotes when a shell would split or expand it. */
static void word(char *buf, size_t len, const char *w)
{
    size_t n = strlen(buf);
    int plain = w[0] != '\0';
    for (const char *p = w; *p; p++)
        if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=,:+", *p))
            plain = 0;
    if (n + 2 >= len)
        return;
    buf[n++] = ' ';
    buf[n] = '\0';
    if (plain) {
        snprintf(buf + n, len - n, "%s", w);
        return;
    }
    buf[n++] = '\'';
    for (const char *p = w; *p && n + 5 < len; p++) {
        if (*p == '\'') {
            memcpy(buf + n, "'\\''", 4);
            n += 4;
        } else {
            buf[n++] = *p;
        }
    }
    buf[n++] = '\'';
    buf[n] = '\0';
}

/* selreport_command, with "--case CASE" before the window when CASE is not NULL */
static void command(const sel_row *row, const char *const *words, size_t n, int worst, const char *c, char *buf,
                    size_t len)
{
    snprintf(buf, len, "deploysim --batch");
    for (size_t k = 0; k < n; k++)
        word(buf, len, words[k]);
    for (size_t k = 0; k < row->nsets; k++) {
        word(buf, len, "--set");
        word(buf, len, row->set[k]);
    }
    if (c) {
        word(buf, len, "--case");
        word(buf, len, c);
    }
    if (worst) {
        char r[64];
        snprintf(r, sizeof r, "%.10g", row->r_ext);
        word(buf, len, "--worst-case");
        word(buf, len, "--rext");
        word(buf, len, r);
    } else {
        word(buf, len, "--design-window");
    }
}

void selreport_command(const sel_row *row, const char *const *words, size_t n, int worst, char *buf, size_t len)
{
    command(row, words, n, worst, NULL, buf, len);
}

static void num(FILE *out, double x)
{
    if (isfinite(x))
        fprintf(out, "%.10g", x);
    else
        fputs("null", out);
}

static void csvnum(FILE *out, double x)
{
    if (isfinite(x))
        fprintf(out, "%.10g", x);
}

static void csvstr(FILE *out, const char *s)
{
    fputc('"', out);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', out);
        fputc(*s, out);
    }
    fputc('"', out);
}

/* ROW's design warnings as one text, "; " between them */
static void warnings_joined(const sel_row *row, char *buf, size_t len)
{
    buf[0] = '\0';
    for (size_t j = 0; j < row->nwarnings; j++) {
        size_t n = strlen(buf);
        snprintf(buf + n, len - n, "%s%s", j ? "; " : "", row->warnings[j]);
    }
}

/* "0.123" or "-" */
static const char *cell(char *buf, size_t len, const char *fmt, double x)
{
    if (isfinite(x))
        snprintf(buf, len, fmt, x);
    else
        snprintf(buf, len, "-");
    return buf;
}

void selreport_text_head(int line, char *buf, size_t len)
{
    if (line == 0)
        snprintf(buf, len, "%4s  %-11s %-22s %-16s %7s %9s %23s %9s %8s %9s %13s %7s", "#", "verdict", "motor",
                 "gearhead", "ratio", "c0", "window", "R_ext", "margin", "gear T", "rated/peak", "mass");
    else
        snprintf(buf, len, "%4s  %-11s %-22s %-16s %7s %9s %23s %9s %8s %9s %13s %7s", "", "", "", "", "",
                 "[Nms/rad]", "[ohm]", "[ohm]", "", "[N m]", "[N m]", "[g]");
}

void selreport_text_row(const sel_row *r, size_t rank, char *buf, size_t len)
{
    char a[32], b[32], c[32], dd[32], g[32], h[32], m[32], win[48], rp[80];
    if (isfinite(r->win_from))
        snprintf(win, sizeof win, "%.4g .. %.4g", r->win_from, r->win_to);
    else
        snprintf(win, sizeof win, "-");
    snprintf(rp, sizeof rp, "%s/%s", cell(g, sizeof g, "%.3g", r->rated_torque),
             cell(h, sizeof h, "%.3g", r->peak_torque));
    snprintf(buf, len, "%4zu%c %-11s %-22s %-16s %7s %9s %23s %9s %8s %9s %13s %7s", rank,
             r->nwarnings ? '!' : ' ', sel_verdict_name(r->verdict), r->motor, r->gearhead,
             cell(a, sizeof a, "%.6g", r->ratio), cell(b, sizeof b, "%.4g", r->c0), win,
             cell(c, sizeof c, "%.4g", r->r_ext), cell(dd, sizeof dd, "%.3g", r->min_margin_rel),
             r->rigid ? "rigid" : cell(m, sizeof m, "%.3g", r->gear_torque), rp,
             cell(h, sizeof h, "%.4g", r->mass * 1e3));
}

void selreport_table(FILE *out, report_format f, const sel_table *t, const char *const *words, size_t nwords,
                     const char *const *cases, size_t ncases)
{
    char cmd[4096], cmd2[4096];
    if (f == REPORT_CSV)
        fputs("rank,motor,gearhead,ratio,stages,short_circuit_damping_nms_rad,verdict,fails,window_from_ohm,"
              "window_to_ohm,window_rel,r_ext_ohm,min_margin_rel,resolution_rel,gear_torque_nm,"
              "rated_torque_nm,peak_torque_nm,gear_torque_margin,motorisation_margin_ecss,"
              "motorisation_margin_nasa,mass_kg,rigid_latch,runs,worst_case,command,warnings\n", out);
    char line[512];
    for (int h = 0; h < 2 && f == REPORT_TEXT; h++) {
        selreport_text_head(h, line, sizeof line);
        fprintf(out, "%s\n", line);
    }
    for (size_t k = 0; k < t->n; k++) {
        const sel_row *r = &t->rows[k];
        selreport_command(r, words, nwords, 0, cmd, sizeof cmd);
        cmd2[0] = '\0';
        if (r->worst_judged)
            selreport_command(r, words, nwords, 1, cmd2, sizeof cmd2);
        /* the numbers after "fails" and "window", in JSON's and CSV's order */
        const struct { const char *name; double v; } nums[] = {
            { "window_rel", r->window_rel }, { "r_ext_ohm", r->r_ext }, { "min_margin_rel", r->min_margin_rel },
            { "resolution_rel", r->resolution_rel }, { "gear_torque_nm", r->gear_torque },
            { "rated_torque_nm", r->rated_torque }, { "peak_torque_nm", r->peak_torque },
            { "gear_torque_margin", r->gear_torque_margin }, { "motorisation_margin_ecss", r->margin_ecss },
            { "motorisation_margin_nasa", r->margin_nasa }, { "mass_kg", r->mass },
        };
        size_t nn = sizeof nums / sizeof nums[0];
        if (f == REPORT_JSON) {
            fprintf(out, "{\"rank\":%zu,\"motor\":", k + 1);
            report_json_string(out, r->motor);
            fputs(",\"gearhead\":", out);
            report_json_string(out, r->gearhead);
            fputs(",\"ratio\":", out);
            num(out, r->ratio);
            fputs(",\"stages\":", out);
            num(out, r->stages ? (double)r->stages : NAN);
            fputs(",\"short_circuit_damping_nms_rad\":", out);
            num(out, r->c0);
            fprintf(out, ",\"verdict\":\"%s\",\"fails\":", sel_verdict_name(r->verdict));
            report_json_string(out, r->fails);
            fputs(",\"window\":", out);
            if (isfinite(r->win_from))
                fprintf(out, "[%.10g,%.10g]", r->win_from, r->win_to);
            else
                fputs("null", out);
            for (size_t j = 0; j < nn; j++) {
                fprintf(out, ",\"%s\":", nums[j].name);
                num(out, nums[j].v);
            }
            fputs(",\"damping_needed_nms_rad\":", out);
            if (isfinite(t->need_from))
                fprintf(out, "[%.10g,%.10g]", t->need_from, t->need_to);
            else
                fputs("null", out);
            fprintf(out, ",\"rigid_latch\":%s,\"runs\":%zu,\"worst_case\":", r->rigid ? "true" : "false", r->runs);
            if (r->worst_judged)
                report_json_string(out, r->worst);
            else
                fputs("null", out);
            fputs(",\"command\":", out);
            report_json_string(out, cmd);
            fputs(",\"worst_case_command\":", out);
            if (cmd2[0])
                report_json_string(out, cmd2);
            else
                fputs("null", out);
            fputs(",\"warnings\":[", out);
            for (size_t j = 0; j < r->nwarnings; j++) {
                if (j)
                    fputc(',', out);
                report_json_string(out, r->warnings[j]);
            }
            fprintf(out, "],\"efficiency_given\":%s,\"case_commands\":[", r->eta_given ? "true" : "false");
            for (size_t ci = 0; ci < ncases; ci++) {
                command(r, words, nwords, 0, cases[ci], cmd, sizeof cmd);
                if (ci)
                    fputc(',', out);
                report_json_string(out, cmd);
            }
            fputs("]}\n", out);
            continue;
        }
        if (f == REPORT_CSV) {
            fprintf(out, "%zu,", k + 1);
            csvstr(out, r->motor);
            fputc(',', out);
            csvstr(out, r->gearhead);
            fputc(',', out);
            csvnum(out, r->ratio);
            fputc(',', out);
            csvnum(out, r->stages ? (double)r->stages : NAN);
            fputc(',', out);
            csvnum(out, r->c0);
            fprintf(out, ",%s,", sel_verdict_name(r->verdict));
            csvstr(out, r->fails);
            fputc(',', out);
            csvnum(out, r->win_from);
            fputc(',', out);
            csvnum(out, r->win_to);
            for (size_t j = 0; j < nn; j++) {
                fputc(',', out);
                csvnum(out, nums[j].v);
            }
            fprintf(out, ",%s,%zu,", r->rigid ? "true" : "false", r->runs);
            csvstr(out, r->worst_judged ? r->worst : "");
            fputc(',', out);
            csvstr(out, cmd);
            fputc(',', out);
            warnings_joined(r, cmd, sizeof cmd);
            csvstr(out, cmd);
            fputc('\n', out);
            continue;
        }
        selreport_text_row(r, k + 1, line, sizeof line);
        fprintf(out, "%s\n", line);
        if (r->fails[0])
            fprintf(out, "      %s: %s\n", r->verdict == SEL_UNREACHABLE ? "why" : "fails", r->fails);
        for (size_t j = 0; j < r->nwarnings; j++)
            fprintf(out, "      ! warning: %s\n", r->warnings[j]);
        fprintf(out, "      check: %s\n", cmd);
        for (size_t ci = 0; ci < ncases; ci++) {
            command(r, words, nwords, 0, cases[ci], cmd, sizeof cmd);
            fprintf(out, "      check: %s\n", cmd);
        }
        if (cmd2[0])
            fprintf(out, "      check: %s\n", cmd2);
    }
}

/* A Markdown table cell: "**FAIL**"-style bold for what fails. */
static const char *md_verdict(sel_verdict v)
{
    return v == SEL_PASSES ? "passes" : v == SEL_FAILS ? "**fails**" : "unreachable";
}

void selreport_markdown(FILE *out, const sel_table *t, const sel_opts *o, const char *const *words,
                        size_t nwords, const char *const *cases, size_t ncases, const diag_warnings *notes)
{
    char cmd[4096], shown[UTF8_ESCAPED_MAX(4096)];
    size_t np = 0, nf = 0, nu = 0;
    for (size_t k = 0; k < t->n; k++) {
        np += t->rows[k].verdict == SEL_PASSES;
        nf += t->rows[k].verdict == SEL_FAILS;
        nu += t->rows[k].verdict == SEL_UNREACHABLE;
    }
    fputs("Every motor preset with every gearhead preset (and each ratio of its family) on the search path", out);
    if (o->motors || o->gearheads) {
        fputs(" whose names match", out);
        if (o->motors) {
            fputs(" `--motors` ", out);
            mdreport_cell(out, o->motors);
        }
        if (o->gearheads) {
            fputs(o->motors ? " and `--gearheads` " : " `--gearheads` ", out);
            mdreport_cell(out, o->gearheads);
        }
    }
    fprintf(out, ", judged against this design's requirements (deploysim --select): the short-circuit damping "
            "c0 = n^2 k_t k_e / R at the gear output; \"unreachable\" when a requirement more damping cannot "
            "help fails already at R_ext = 0; else the design window over R_ext in the nominal design%s, the "
            "recommended R_ext, %sthe lock-up gear torque against the gearhead's rated and peak torque, the "
            "smallest relative requirement margin and the mass. %zu combination%s: %zu pass%s, %zu fail, "
            "%zu unreachable (%zu runs); ranked by %s, passing rows first.\n\n",
            ncases ? " and every case" : "", t->n && t->rows[0].worst_judged ? "its worst case, " : "",
            t->n, t->n == 1 ? "" : "s", np, np == 1 ? "es" : "", nf, nu, t->runs, sel_rank_name(o->rank));
    fputs("| # | verdict | motor | gearhead | ratio | c0 [N m s/rad] | window [ohm] | R_ext [ohm] | "
          "smallest margin | gear torque [N m] | rated / peak [N m] | gear torque margin | mass [g] |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n", out);
    for (size_t k = 0; k < t->n; k++) {
        const sel_row *r = &t->rows[k];
        char a[32], b[32], c[32], dd[32], g[32], h[32], m[32], gm[32], ms[32], win[64];
        if (isfinite(r->win_from))
            snprintf(win, sizeof win, "%.4g .. %.4g", r->win_from, r->win_to);
        else
            snprintf(win, sizeof win, "-");
        fprintf(out, "| %zu%s | %s | ", k + 1, r->nwarnings ? " !" : "", md_verdict(r->verdict));
        mdreport_cell(out, r->motor);
        fputs(" | ", out);
        mdreport_cell(out, r->gearhead);
        fprintf(out, " | %s | %s | %s | %s | %s | %s | %s / %s | %s | %s |\n", cell(a, sizeof a, "%.6g", r->ratio),
                cell(b, sizeof b, "%.4g", r->c0), win, cell(c, sizeof c, "%.4g", r->r_ext),
                cell(dd, sizeof dd, "%.3g", r->min_margin_rel),
                r->rigid ? "rigid latch" : cell(m, sizeof m, "%.4g", r->gear_torque),
                cell(g, sizeof g, "%.3g", r->rated_torque), cell(h, sizeof h, "%.3g", r->peak_torque),
                cell(gm, sizeof gm, "%.3g", r->gear_torque_margin), cell(ms, sizeof ms, "%.4g", r->mass * 1e3));
    }
    fputc('\n', out);
    if (nf + nu > 0) {
        fputs("What fails, and why a row is unreachable:\n\n", out);
        for (size_t k = 0; k < t->n; k++) {
            const sel_row *r = &t->rows[k];
            if (!r->fails[0])
                continue;
            fprintf(out, "- %zu, ", k + 1);
            mdreport_cell(out, r->motor);
            fputs(" + ", out);
            mdreport_cell(out, r->gearhead);
            fprintf(out, " (%g:1): ", r->ratio);
            mdreport_cell(out, r->fails);
            fputc('\n', out);
        }
        fputc('\n', out);
    }
    size_t nwarned = 0;
    for (size_t k = 0; k < t->n; k++)
        nwarned += t->rows[k].nwarnings > 0;
    if (nwarned > 0) {
        fputs("The design warnings of the rows marked !:\n\n", out);
        for (size_t k = 0; k < t->n; k++)
            for (size_t j = 0; j < t->rows[k].nwarnings; j++) {
                fprintf(out, "- %zu: ", k + 1);
                mdreport_cell(out, t->rows[k].warnings[j]);
                fputc('\n', out);
            }
        fputc('\n', out);
    }
    if (notes && notes->n > 0) {
        fputs("Notes of the trade:\n\n", out);
        for (size_t k = 0; k < notes->n; k++) {
            fputs("- ", out);
            mdreport_cell(out, notes->msg[k]);
            fputc('\n', out);
        }
        fputc('\n', out);
    }
    fputs("The command that checks each row (its window; each case's; its worst case at its R_ext):\n\n```sh\n",
          out);
    for (size_t k = 0; k < t->n; k++) {
        const sel_row *r = &t->rows[k];
        snprintf(cmd, sizeof cmd, "# %zu %s: %s + %s (%g:1)", k + 1, sel_verdict_name(r->verdict), r->motor,
                 r->gearhead, r->ratio);
        fprintf(out, "%s\n", utf8_escape(cmd, shown, sizeof shown));
        selreport_command(r, words, nwords, 0, cmd, sizeof cmd);
        fprintf(out, "%s\n", utf8_escape(cmd, shown, sizeof shown));
        for (size_t ci = 0; ci < ncases; ci++) {
            command(r, words, nwords, 0, cases[ci], cmd, sizeof cmd);
            fprintf(out, "%s\n", utf8_escape(cmd, shown, sizeof shown));
        }
        if (r->worst_judged) {
            selreport_command(r, words, nwords, 1, cmd, sizeof cmd);
            fprintf(out, "%s\n", utf8_escape(cmd, shown, sizeof shown));
        }
    }
    fputs("```\n\n", out);
}
