/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Description
    The step's writes: a checkpoint (fluid fields and the LIGGGHTS
    restart of the same time) at the write times, at an agreed stop signal
    and at the end; after a stop the end time becomes now, so the loop ends
    as it does at the end time. Included in the time loop of
    stirtankDemFoam.C.

\*---------------------------------------------------------------------------*/

// Checkpoints at the write times, at a stop signal, and always at the
// end, so a finished or stopped run can be continued from where it is
const bool stopped = stop.agreed();
const bool lastStep =
    stopped
 || runTime.value() > runTime.endTime().value() - 0.5*runTime.deltaTValue();
const bool checkpoint = runTime.writeTime() || lastStep;
if (coupling.valid() && checkpoint)
{
    coupling->writeRestart
    (
        "DEM/restart/liggghts.restart." + runTime.timeName()
    );
}
if (checkpoint && !runTime.writeTime())
{
    runTime.writeNow();
}
else
{
    runTime.write();
}
lastGoodTime = runTime.value();

runTime.printExecutionTime(Info);
if (stopped)
{
    // ends the loop as the end time does (function objects end too)
    Info<< "Signal " << stop.signal() << ": checkpoint written at t = "
        << runTime.timeName() << ", stopping\n" << endl;
    runTime.setEndTime(runTime.value());
}
