/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Description
    The PIMPLE loop of one time step (momentum, pressure, turbulence),
    skipped or left as soon as the stability monitor has failed the step.
    Included in the time loop of stirtankDemFoam.C.

\*---------------------------------------------------------------------------*/

if (!monitor.failed())
{
    while (pimple.loop())
    {
        #include "UEqn.H"

        while (!monitor.failed() && pimple.correct())
        {
            #include "pEqn.H"
        }
        if (monitor.failed())
        {
            break;
        }

        if (pimple.turbCorr())
        {
            laminarTransport.correct();
            turbulence->correct();
        }
    }
}
