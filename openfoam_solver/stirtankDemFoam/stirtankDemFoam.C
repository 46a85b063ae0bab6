/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Application
    stirtankDemFoam

Description
    Transient incompressible CFD-DEM solver: volume-averaged Navier-Stokes
    (thesis model A or B) with PIMPLE, MRF, OpenFOAM turbulence and
    fvOptions, coupled in the same MPI job to LIGGGHTS, which runs as a
    library. Drag is implicit in the fluid (and optionally in the particles);
    models for drag, void fraction and other forces are chosen by name in
    constant/couplingProperties. Without that file the solver is
    pimpleFoam on a static mesh, operation for operation.

    Every step is checked (stabilityMonitor); a failing run writes its last
    good fluid state, divergence.json, and exits with status 3.

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "singlePhaseTransportModel.H"
#include "turbulentTransportModel.H"
#include "pimpleControl.H"
#include "fvOptions.H"
#include "demCoupling.H"
#include "couplingTools.H"
#include "stabilityMonitor.H"
#include "stopSignal.H"
#include "voidfractionFrameRate.H"
#include "sigFpe.H"

#include <chrono>

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "CFD-DEM (OpenFOAM + LIGGGHTS in one job) for solid-liquid"
        " stirred tanks; pimpleFoam when the case has no couplingProperties."
    );

    #include "postProcess.H"

    #include "addCheckCaseOptions.H"
    #include "setRootCaseLists.H"
    // The checkpoint signal, agreed on by all ranks at the end of each step
    // (declared before the Time so that it outlives it: stopSignal.H)
    const stopSignal stop;
    #include "createTime.H"
    stop.takeOver();
    #include "createMesh.H"
    #include "createControl.H"
    #include "createFields.H"
    #include "initContinuityErrs.H"

    turbulence->validate();

    // Non-finite values are the stability monitor's to catch (it keeps the
    // last good state and writes the diagnosis); OpenFOAM's floating-point
    // trap would kill the job at the first NaN with neither
    sigFpe::unset();

    Info<< "\nStarting time loop\n" << endl;

    scalar lastGoodTime = runTime.value();
    volScalarField pGood("pGood", p);

    while (runTime.run())
    {
        pGood = p;
        ++runTime;

        Info<< "Time = " << runTime.timeName() << nl << endl;

        if (coupling.valid())
        {
            coupling->evolve();
            monitor.checkParticles
            (
                coupling->nNonFinite(),
                coupling->nLost(),
                coupling->rawMinVoidfraction(),
                runTime.value()
            );
            Info<< "Coupling: " << coupling->nParticles() << " particles, min raw"
                << " void fraction " << coupling->rawMinVoidfraction() << endl;
        }

        // The void fraction's change in the rotating frame less the lab's, for
        // continuity and momentum in the MRF zones (voidfractionFrameRate.H)
        tmp<volScalarField> tFrameRate;
        if (coupling.valid() && ddtVoidfraction && MRF.active())
        {
            tFrameRate = voidfractionFrameRate(MRF, voidfraction);
        }

        const auto tFluid0 = std::chrono::steady_clock::now();
        #include "pimpleLoop.H"
        const scalar tFluid = std::chrono::duration<double>
        (
            std::chrono::steady_clock::now() - tFluid0
        ).count();

        #include "courantNo.H"
        Info<< "Courant Number max: " << CoNum << endl;
        monitor.checkFluid(U, p, CoNum, runTime.value());

        if (coupling.valid())
        {
            coupling->writeLog(CoNum, tFluid);
        }

        if (monitor.failed())
        {
            // Roll the fluid back to the start of this step and keep it. The
            // fields first: once the time index moves back, assigning a field
            // would first store its failed values as its old time
            U = U.oldTime();
            phi = phi.oldTime();
            p = pGood;
            voidfraction = voidfraction.oldTime();
            runTime.setTime(lastGoodTime, runTime.timeIndex() - 1);
            runTime.writeNow();
            monitor.writeDiagnosis(runTime.globalPath()/"divergence.json", lastGoodTime);
            // No rank may leave before the master has written the diagnosis: exit(3)
            // aborts MPI, and a rank that got there first killed the master mid-write
            // (Table 8's 3D stopped with status 3 and no divergence.json)
            returnReduce(label(1), sumOp<label>());
            break;
        }

        #include "writeCheckpoint.H"
    }

    const bool failed = monitor.failed();
    coupling.clear();

    if (failed)
    {
        // Status 3 tells the Python side to read divergence.json; exit through
        // Pstream so a parallel run finalises MPI and mpirun passes the status on
        Info<< "Stopped by the stability checks\n" << endl;
        UPstream::exit(3);
    }

    Info<< "End\n" << endl;

    return 0;
}


// ************************************************************************* //
