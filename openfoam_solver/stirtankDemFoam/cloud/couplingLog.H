/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::couplingLog, Foam::particleForceLog

Description
    The coupling's two logs, written by the master rank:
    postProcessing/coupling.dat, one row per coupling step (what the stability
    checks, the progress lines and the momentum bookkeeping read; its columns
    are a contract with stirtank_orchestrator.runner.progress), and, with
    forceLog N, postProcessing/particleForces.dat: per step, for atom ids
    1..N, what the particle saw and each model's force.

SourceFiles
    couplingLog.C

\*---------------------------------------------------------------------------*/

#ifndef couplingLog_H
#define couplingLog_H

#include "Time.H"
#include "OFstream.H"
#include "autoPtr.H"

namespace Foam
{

//- Wall seconds of one coupling step's phases
struct phaseTimes
{
    scalar dem = 0, locate = 0, voidfraction = 0, forces = 0, exchange = 0;
};


//- One coupling step's figures, a row of coupling.dat
struct couplingRow
{
    label nParticles = 0;
    label nLost = 0;
    label nNonFinite = 0;
    scalar minVoidfractionRaw = 1;
    scalar minVoidfraction = 1;
    vector sumForce = Zero;
    scalar courant = 0;
    phaseTimes times;
    scalar tFluid = 0;
    vector sumReacting = Zero;
    vector sumFluidSource = Zero;
    vector sumFluidSolved = Zero;
};


class couplingLog
{
    mutable autoPtr<OFstream> os_;

public:

    //- Open postProcessing/coupling.dat (master) and write its header
    explicit couplingLog(const Time& runTime);

    void write(const word& timeName, const couplingRow& row) const;
};


class particleForceLog
{
    mutable autoPtr<OFstream> os_;

public:

    //- Open postProcessing/particleForces.dat (master), one column triple
    //  per force model after the fixed ones
    particleForceLog(const Time& runTime, const wordList& modelNames);

    //- Rows of width vectors per atom id (summed over ranks), each divided
    //  by how many ranks saw it; ids nobody saw are left out
    void write
    (
        const word& timeName,
        const List<vector>& rows,
        const labelList& seen,
        label width
    ) const;
};

} // namespace Foam

#endif
