/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "couplingLog.H"
#include "OSspecific.H"

namespace
{

//- Open a log of the master rank. A run that starts after t = 0 (a resume or
//  a fork) appends: the rows before its start time, cut to the checkpoint by
//  the Python side, stay, so the file holds the whole history even when the
//  job is killed before it ends. hasHeader: the file already has its rows.
Foam::autoPtr<Foam::OFstream> openLog
(
    const Foam::Time& runTime,
    const Foam::word& name,
    bool& hasHeader
)
{
    hasHeader = false;
    if (!Foam::Pstream::master())
    {
        return nullptr;
    }
    const Foam::fileName dir(runTime.globalPath()/"postProcessing");
    Foam::mkDir(dir);
    const Foam::fileName file(dir/name);
    const bool append = runTime.startTime().value() > 0 && Foam::fileSize(file) > 0;
    Foam::autoPtr<Foam::OFstream> os
    (
        new Foam::OFstream
        (
            file,
            Foam::IOstream::ASCII,
            Foam::IOstream::currentVersion,
            Foam::IOstream::UNCOMPRESSED,
            append
        )
    );
    os().precision(12);
    hasHeader = append;
    return os;
}

} // namespace


Foam::couplingLog::couplingLog(const Time& runTime)
:
    os_(nullptr)
{
    bool hasHeader = false;
    os_ = openLog(runTime, "coupling.dat", hasHeader);
    if (os_.valid() && !hasHeader)
    {
        os_()
            << "# time nParticles nLost nNonFinite minVoidfractionRaw"
            << " minVoidfraction sumFx sumFy sumFz courant"
            << " tDEM tLocate tVoidfraction tForces tExchange tFluid"
            << " sumReactingFx sumReactingFy sumReactingFz"
            << " sumFluidSourcex sumFluidSourcey sumFluidSourcez"
            << " sumFluidSolvedx sumFluidSolvedy sumFluidSolvedz" << nl;
    }
}


void Foam::couplingLog::write(const word& timeName, const couplingRow& r) const
{
    if (!os_.valid())
    {
        return;
    }
    const auto v = [](Ostream& os, const vector& x) -> Ostream&
    {
        return os << ' ' << x.x() << ' ' << x.y() << ' ' << x.z();
    };
    OFstream& os = os_();
    os  << timeName << ' ' << r.nParticles << ' ' << r.nLost << ' ' << r.nNonFinite
        << ' ' << r.minVoidfractionRaw << ' ' << r.minVoidfraction;
    v(os, r.sumForce);
    os  << ' ' << r.courant << ' ' << r.times.dem << ' ' << r.times.locate << ' '
        << r.times.voidfraction << ' ' << r.times.forces << ' ' << r.times.exchange
        << ' ' << r.tFluid;
    v(os, r.sumReacting);
    v(os, r.sumFluidSource);
    v(os, r.sumFluidSolved);
    os  << endl;
}


Foam::particleForceLog::particleForceLog
(
    const Time& runTime,
    const wordList& modelNames
)
:
    os_(nullptr)
{
    bool hasHeader = false;
    os_ = openLog(runTime, "particleForces.dat", hasHeader);
    if (os_.valid() && !hasHeader)
    {
        OFstream& os = os_();
        os  << "# time id x y z Ufx Ufy Ufz vx vy vz omegax omegay omegaz"
            << " curlUx curlUy curlUz dvdtx dvdty dvdtz"
            << " laplacianUx laplacianUy laplacianUz dragx dragy dragz";
        for (const word& n : modelNames)
        {
            os  << ' ' << n << "x " << n << "y " << n << 'z';
        }
        os  << " torquex torquey torquez" << nl;
    }
}


void Foam::particleForceLog::write
(
    const word& timeName,
    const List<vector>& rows,
    const labelList& seen,
    const label width
) const
{
    if (!os_.valid())
    {
        return;
    }
    OFstream& os = os_();
    forAll(seen, i)
    {
        if (!seen[i])
        {
            continue;
        }
        os  << timeName << ' ' << i + 1;
        for (label k = 0; k < width; ++k)
        {
            const vector x = rows[i*width + k]/seen[i];
            os  << ' ' << x.x() << ' ' << x.y() << ' ' << x.z();
        }
        os  << nl;
    }
    os.flush();
}
