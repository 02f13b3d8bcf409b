"""The ``raildyn`` command line (typer)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="raildyn: railway vehicle-track dynamics simulator.")
console = Console(width=None if sys.stdout.isatty() else 160)


def _progress_bar(description: str):
    """A rich progress bar over simulated time, with real-time factor and ETA."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    progress = Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                        TextColumn("{task.completed:.2f}/{task.total:.2f} s simulated"),
                        TextColumn("RTF {task.fields[rtf]}"), TimeElapsedColumn(), TimeRemainingColumn(),
                        console=Console(stderr=True), transient=False)
    task = progress.add_task(description, total=1.0, rtf="-")

    def callback(t_sim: float, t_end: float, wall: float) -> bool:
        rtf = f"{wall / t_sim:.3f}" if t_sim > 0 else "-"
        progress.update(task, total=t_end, completed=t_sim, rtf=rtf)
        return True

    return progress, callback


@app.command()
def verify(
    as_json: bool = typer.Option(False, "--json", help="Print the rows as a JSON list."),
    area: list[str] = typer.Option(None, "--area", help="Only these areas (repeatable)."),
) -> None:
    """Run the verification manual: every validation case against its reference."""
    from raildyn import verification

    checks = verification.run(areas=area or None)
    if as_json:
        sys.stdout.write(json.dumps([c.to_dict() for c in checks], indent=1) + "\n")
    else:
        table = Table(title="raildyn verification manual", show_lines=False)
        for col in ("id", "area", "quantity", "reference", "value", "tolerance", "source", "verdict"):
            table.add_column(col, overflow="fold")
        for c in checks:
            tol = f"{c.tolerance:.3g}" + (" rel" if c.relative else "")
            table.add_row(c.id, c.area, c.quantity, f"{c.reference:.6g} {c.unit}".strip(), f"{c.value:.6g}", tol,
                          c.source, "[green]pass[/green]" if c.passed else "[red]FAIL[/red]")
        console.print(table)
        failed = sum(not c.passed for c in checks)
        console.print(f"{len(checks) - failed} passed, {failed} failed")
    if any(not c.passed for c in checks):
        raise typer.Exit(code=1)


@app.command()
def demo(
    output: Path = typer.Option(Path("demo_results"), "-o", "--output", help="Folder for demo.nc and demo.png."),
    duration: float = typer.Option(4.0, help="Simulated time [s]."),
) -> None:
    """Run the demonstration case (flexible carbody with suspended equipment) and write its results."""
    from raildyn import demo as demo_case
    from raildyn.results import open_results

    progress, callback = _progress_bar("demo")
    with progress:
        result, figure = demo_case.run_demo(output, duration, progress=callback)
    ds = open_results(result.path)
    table = Table(title=f"demo: {duration:g} s simulated in {result.wall_seconds:.2f} s "
                        f"(real-time factor {result.real_time_factor:.4f})")
    steady = demo_case.steady_mask(ds["time"].values)
    for col in ("channel", "unit", f"r.m.s. (t >= {ds['time'].values[steady][0]:g} s)", "max |.|"):
        table.add_column(col)
    for name in ds.data_vars:
        values = ds[name].values[steady]
        table.add_row(name, ds[name].attrs.get("units", ""), f"{(values**2).mean() ** 0.5:.4g}",
                      f"{abs(values).max():.4g}")
    console.print(table)
    console.print(f"results: {result.path}\nfigure:  {figure}")


@app.command()
def info() -> None:
    """Versions of raildyn and of its compiled dependencies."""
    from raildyn import _core, __version__

    console.print(f"raildyn {__version__} (core {_core.__version__}), SUNDIALS {_core.sundials_version}, "
                  f"Eigen {_core.eigen_version}")
    console.print("integrators: zhai, newmark, generalized_alpha, arkode, cvode (dense | sparse KLU)")


def main() -> None:
    app()


if __name__ == "__main__":
    main()
