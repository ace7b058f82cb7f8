"""Plot labels with the thesis's symbols typeset: ``tex("chi = v / v_p")`` gives
"$\\chi$ = $v$ / $v_p$" (matplotlib's mathtext), and `typeset` applies it to every label, title
and legend entry of a figure, so that a plot's code can write its labels as plain text once.
"""
import re

# The symbols as plain text writes them, and as mathtext (matched as whole tokens, longest first)
SYMBOLS = {
    # chapter 3: the contact laws
    "delta_max^p": r"\delta_{max}^p", "delta_c": r"\delta_c", "delta_max": r"\delta_{max}", "delta": r"\delta",
    "beta*": r"\beta^*", "gamma0": r"\gamma_0", "phi_f'": r"\phi_f'", "phi_f": r"\phi_f", "kp'": r"k_p'",
    "e_n": "e_n", "e_i": "e_i", "e_o": "e_o", "v_p": "v_p", "v_a": "v_a", "f_a": "f_a", "chi": r"\chi",
    "eta": r"\eta", "beta": r"\beta",
    # the bulk chapters
    "mu_global": r"\mu_{global}", "mu_p": r"\mu_p", "mu_iso": r"\mu_{iso}", "mu": r"\mu", "F_dev": r"F_{dev}",
    "F_v": "F_v", "p*": "p^*", "kappa": r"\kappa", "alpha": r"\alpha", "gamma": r"\gamma", "f0": "f_0",
    "<f>": r"\langle f\rangle", "<m>": r"\langle m\rangle", "<d>": r"\langle d\rangle", "R_s": "R_s",
    "R_c": "R_c", "W_top": "W_{top}", "W": "W", "H": "H", "h": "h", "nu": r"\nu", "Omega": r"\Omega",
    "kn": "k_n", "p": "p", "I": "I", "tau": r"\tau", "f": "f", "g": "g",
}
_PATTERN = re.compile(r"(?<![A-Za-z_<])(" + "|".join(re.escape(a) for a in sorted(SYMBOLS, key=len, reverse=True))
                      + r")(?![A-Za-z_>])")


def tex(text):
    """A label with the thesis's symbols typeset as mathtext; text that already holds mathtext
    ($...$) is left as it is."""
    if not text or "$" in text:
        return text
    out = _PATTERN.sub(lambda m: f"${SYMBOLS[m.group(1)]}$", text)
    parts = out.split("$")  # even parts: plain text; odd: the mathtext just made
    for k in range(0, len(parts), 2):
        t = re.sub(r"(?<![A-Za-z_])v(?![A-Za-z_(])", "$v$", parts[k])  # the impact velocity
        t = re.sub(r"(?<![A-Za-z0-9_.])e(?![A-Za-z0-9_])", "$e$", t)  # the restitution (not 1e-3's e)
        parts[k] = re.sub(r"\^\((-?[0-9/.]+)\)", r"$^{\1}$", t)  # powers: ^(-1/2)
    out = "$".join(parts).replace("$$", "")
    return out if _parses(out) else text  # a label that mathtext cannot read stays plain


def _parses(text):
    from matplotlib.mathtext import MathTextParser

    try:
        MathTextParser("path").parse(text)
    except ValueError:
        return False
    return True


def typeset(fig):
    """Every axis label, title and legend entry of ``fig`` through `tex` (in place); returns fig."""
    for ax in fig.axes:
        ax.set_xlabel(tex(ax.get_xlabel()))
        ax.set_ylabel(tex(ax.get_ylabel()))
        ax.set_title(tex(ax.get_title()), fontsize=ax.title.get_fontsize())
        legend = ax.get_legend()
        if legend is not None:
            for t in legend.get_texts():
                t.set_text(tex(t.get_text()))
            if legend.get_title().get_text():
                legend.get_title().set_text(tex(legend.get_title().get_text()))
    return fig
